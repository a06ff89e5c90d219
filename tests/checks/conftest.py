"""Helpers for the check tests: sample robots with one planted defect."""

from __future__ import annotations

import pytest

from robodyn.description.samples import samples_dir


@pytest.fixture
def variant(tmp_path):  # type: ignore[no-untyped-def]
    """variant(robot, old, new, ...) → path of a copy with each `old` replaced by `new`."""
    def make(robot: str, *replacements: str, name: str = "variant.urdf") -> str:
        text = (samples_dir() / f"{robot}.urdf").read_text()
        for old, new in zip(replacements[::2], replacements[1::2], strict=True):
            assert old in text, old
            text = text.replace(old, new, 1)
        path = tmp_path / name
        path.write_text(text)
        return str(path)
    return make


