"""Extreme floats (subnormal, huge, −0) in a link's mass, inertia and shapes: findings, never
an exception, in every inertia, units, geometry and tensor rule (and fix's plan)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robodyn.checks.fix import plan_fixes
from robodyn.checks.inventory import collect_inventory
from robodyn.checks.options import CheckOptions
from robodyn.checks.runner import check_links
from robodyn.checks.tensors import nearest_valid
from robodyn.description.load import parse_description

from check_support import findings

EXTREME = ["1e-320", "5e-324", "1e308", "-0.0", "0", "-1e308", "1.7976931348623157e308",
           "2.3", "0.01", "-5e-324"]
INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
SHAPES = ('<box size="{0} {1} {2}"/>', '<cylinder radius="{0}" length="{1}"/>',
          '<sphere radius="{0}"/>')


def urdf(mass: str, inertia: dict[str, str], shape: str) -> str:
    """A one-joint arm whose moving link has these numbers and this collision shape."""
    values = " ".join(f'{name}="{inertia[name]}"' for name in INERTIA)
    return f"""<?xml version="1.0"?>
<robot name="extreme">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0 0 0.1"/><mass value="{mass}"/><inertia {values}/></inertial>
    <collision><geometry>{shape}</geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>
"""


VALUE = st.sampled_from(EXTREME)


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(VALUE, st.fixed_dictionaries({name: VALUE for name in INERTIA}),
       st.sampled_from(SHAPES), st.tuples(VALUE, VALUE, VALUE))
def test_link_rules_survive_extreme_floats(tmp_path_factory, mass, inertia, shape, sizes):
    """check's link rules, the report's inventory, the nearest valid tensor and fix's plan
    give findings or refusals on extreme numbers, never an exception."""
    text = urdf(mass, inertia, shape.format(*sizes))
    path = tmp_path_factory.mktemp("extreme") / "extreme.urdf"
    path.write_text(text)
    try:
        description = parse_description(text.encode(), str(path), lenient=True)
    except Exception as exc:
        assert type(exc).__name__ == "URDFError", exc
        return
    options = CheckOptions()
    assert all(f.message for f in check_links(description, options))
    link = description.link("arm")
    if link.inertial is not None:
        with np.errstate(all="ignore"):
            nearest_valid(link.inertial.tensor(), 1e-3)
    plan_fixes(str(path), options)


@pytest.mark.parametrize("value", ["1e-320", "5e-324", "1e308", "-0.0"])
def test_whole_check_survives_isotropic_extremes(tmp_path, value):
    """ixx = iyy = izz = value on a 2.3 kg link: every family (dynamics, payload, the
    report's inventory) answers with findings, the subnormal ones U001 with no density."""
    inertia = dict.fromkeys(INERTIA, "0") | {"ixx": value, "iyy": value, "izz": value}
    path = tmp_path / "extreme.urdf"
    path.write_text(urdf("2.3", inertia, '<sphere radius="0.05"/>'))
    result = findings(str(path), samples=2, duration=0.02, collect=True)
    assert all(f.message for f in result)
    if value in ("1e-320", "5e-324"):
        (u001,) = [f for f in result if f.rule == "U001"]
        assert "over 1e308 kg/m³" in u001.message and "far too small" in u001.message


def test_inventory_density_of_a_subnormal_tensor(tmp_path):
    """The report's link table gives the subnormal tensor an infinite box density."""
    from robodyn.checks.context import Target
    from robodyn.model import build_model

    inertia = dict.fromkeys(INERTIA, "0") | dict.fromkeys(("ixx", "iyy", "izz"), "1e-320")
    text = urdf("2.3", inertia, '<sphere radius="0.05"/>')
    description = parse_description(text.encode(), "extreme.urdf", lenient=True)
    target = Target("extreme.urdf", description, build_model(description), CheckOptions())
    with np.errstate(all="ignore"):
        collect_inventory(target)
    (row,) = [r for r in target.evidence["links"] if r["name"] == "arm"]
    assert row["density"] == float("inf")
