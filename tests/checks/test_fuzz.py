"""check never raises, whatever numbers a URDF holds (property-based)."""

from __future__ import annotations

import re

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robodyn.description.samples import samples_dir

from check_support import findings

TEXT = (samples_dir() / "ir6.urdf").read_text()
NUMBERS = [m.span() for m in re.finditer(r"(?<=[\" ])-?\d+(\.\d+)?(e-?\d+)?(?=[\" ])", TEXT)]
VALUES = st.one_of(
    st.sampled_from(["0", "-0", "1e300", "-1e300", "1e-300", "-1", "1e15", "3.3e-320"]),
    st.floats(allow_nan=False, allow_infinity=False).map(repr))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                 HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.sampled_from(range(len(NUMBERS))), VALUES), min_size=1,
                max_size=4))
def test_check_survives_any_numbers(tmp_path_factory, edits):
    """Replacing numbers with extreme values gives findings, never an exception."""
    text = TEXT
    for index, value in sorted(edits, reverse=True):
        start, end = NUMBERS[index]
        text = text[:start] + value + text[end:]
    path = tmp_path_factory.mktemp("fuzz") / "fuzzed.urdf"
    path.write_text(text)
    result = findings(str(path), samples=2, duration=0.02)
    assert all(f.message for f in result)
