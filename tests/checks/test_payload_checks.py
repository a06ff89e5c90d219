"""Payload rules against the SCARA's closed form: the quill holds (0.8 kg + m) g ≤ 200 N."""

from __future__ import annotations

import pytest

from robodyn.findings import Severity
from robodyn.io.samples import samples_dir
from robodyn.model import Payload

from check_support import only

SCARA = str(samples_dir() / "scara.urdf")


def test_capacity_is_exact():
    """P003: the largest payload is 200 / 9.81 − 0.8 kg, limited by the quill."""
    (f,) = only(SCARA, "P003", payload=Payload(1.0, "tool0"))
    assert f"is {200 / 9.81 - 0.8:.4g} kg, limited by joint 'quill'" in f.message


def test_holding_torque_added_is_reported():
    """P001: 5 kg on the quill adds 5 g N of holding force."""
    (f,) = only(SCARA, "P001", payload=Payload(5.0, "tool0"))
    assert f.severity == Severity.INFO and f"quill {5 * 9.81:.4g}" in f.message


@pytest.mark.parametrize("mass, exceeded", [(19.0, False), (20.0, True)])
def test_effort_limit_exceeded_at_the_joint(mass, exceeded):
    """P002 fires just above the capacity, not just below."""
    found = only(SCARA, "P002", payload=Payload(mass, "tool0"))
    assert bool(found) == exceeded
    if exceeded:
        assert found[0].subject == "quill" and found[0].severity == Severity.WARNING
