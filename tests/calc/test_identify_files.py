"""The files `identify` writes (calc/identify_files.py): the URDF edited value by value
(read back with lxml, every other byte compared with the input), elements inserted where
missing, the errors for what cannot be edited, and the rotor file read back with tomllib
and with robodyn's own rotor reader."""

from __future__ import annotations

import difflib
import tomllib

import numpy as np
import pytest
from lxml import etree

from robodyn.calc.identify_files import edited_urdf, number, rotors_text, urdf_bytes
from robodyn.errors import InputError
from robodyn.identification.merge import LinkInertial
from robodyn.values.rotors import load_rotors

from support import sample

BOB = LinkInertial(1.25, (0.01, -0.002, -0.48), (0.002, 1e-5, -2e-5, 0.0021, 0.0, 0.0019))
KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _changed_lines(before: str, after: str) -> list[str]:
    """The lines of `after` that differ from `before` (same line count asserted)."""
    assert before.count("\n") == after.count("\n")
    return [line[2:] for line in difflib.ndiff(before.splitlines(), after.splitlines())
            if line.startswith("+ ")]


def _inertial(text: str, link: str) -> tuple[float, list[float], list[float], str | None]:
    """mass, origin xyz, the six tensor values and the origin's rpy of a link, per lxml."""
    element = etree.fromstring(text.encode()).find(f"link[@name='{link}']/inertial")
    assert element is not None
    origin = element.find("origin")
    tensor = element.find("inertia")
    return (float(element.find("mass").get("value")),
            [float(v) for v in origin.get("xyz").split()],
            [float(tensor.get(k)) for k in KEYS], origin.get("rpy"))


@pytest.mark.parametrize(("value", "text"), [
    (0.0, "0"), (-0.0, "0"), (1.5, "1.5"), (1e-5, "1e-05"), (1 / 3, "0.3333333333"),
    (-2.5e300, "-2.5e+300"), (123456789012.0, "1.23456789e+11"), (-7.0, "-7")])
def test_number_writes_ten_significant_digits(value, text):
    """10 significant digits, exponents signed with two digits or more, exact 0 as 0."""
    assert number(value) == text


def test_number_round_trips_to_ten_digits(rng):
    """Any float read back from its text is itself to 5e-10 relative."""
    for value in rng.normal(size=50) * 10.0 ** rng.integers(-12, 12, size=50):
        assert float(number(value)) == pytest.approx(value, rel=5e-10, abs=0)


def test_edits_replace_values_and_keep_every_other_byte():
    """The pendulum's bob inertial and pivot dynamics: lxml reads the new values back,
    the lines changed are exactly the origin, mass, inertia and dynamics lines, and the
    comment, the base link and the rest stay byte for byte (no rpy added where there
    was none)."""
    text = sample("pendulum").read_text()
    out = edited_urdf(text, {"bob": BOB}, {"pivot": (0.125, 0.5)})
    mass, com, tensor, rpy = _inertial(out, "bob")
    assert mass == 1.25 and rpy is None
    np.testing.assert_array_equal(com, BOB.com)
    np.testing.assert_array_equal(tensor, BOB.inertia)
    dynamics = etree.fromstring(out.encode()).find("joint[@name='pivot']/dynamics")
    assert (dynamics.get("damping"), dynamics.get("friction")) == ("0.125", "0.5")
    changed = _changed_lines(text, out)
    assert [line.strip().split()[0] for line in changed] == [
        "<origin", "<mass", "<inertia", "<dynamics"]
    assert _inertial(out, "base") == _inertial(text, "base")
    assert out.startswith(text[:text.index("<robot")])  # declaration and comment


def test_an_origin_rpy_is_set_to_zero():
    """An inertial rotated by rpy: the identified tensor is in link axes, so rpy becomes
    "0 0 0" (kept as an attribute, in its place)."""
    text = sample("pendulum").read_text().replace('<origin xyz="0 0 -0.5"/>\n      <mass',
                                                  '<origin xyz="0 0 -0.5" rpy="0.1 0 0"/>\n'
                                                  '      <mass')
    assert 'rpy="0.1 0 0"' in text
    out = edited_urdf(text, {"bob": BOB}, {})
    assert _inertial(out, "bob")[3] == "0 0 0"


LINKS = """<robot name="r">
  <link name="bare">
    <visual><geometry><box size="1 1 1"/></geometry></visual>
  </link>
  <link name="no_origin">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <link name="empty"/>
  <link name="massless"><inertial><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
  </inertial></link>
  <joint name="j" type="revolute"><parent link="bare"/><child link="no_origin"/>
    <limit effort="1" velocity="1" lower="-1" upper="1"/>
  </joint>
</robot>
"""


def test_missing_elements_are_inserted_one_level_in():
    """A link without <inertial> gets a whole one, an inertial without <origin> gets
    one (rpy 0), a joint without <dynamics> gets one: each a child indented two spaces
    past its parent, read back by lxml with the values given."""
    out = edited_urdf(LINKS, {"bare": BOB, "no_origin": BOB}, {"j": (0.0, 0.25)})
    for link in ("bare", "no_origin"):
        mass, com, tensor, rpy = _inertial(out, link)
        assert mass == BOB.mass and rpy == "0 0 0", link
        np.testing.assert_array_equal(com, BOB.com)
        np.testing.assert_array_equal(tensor, BOB.inertia)
    dynamics = etree.fromstring(out.encode()).find("joint[@name='j']/dynamics")
    assert (dynamics.get("damping"), dynamics.get("friction")) == ("0", "0.25")
    lines = out.splitlines()
    at = lines.index('  <link name="bare">')
    assert lines[at + 1] == "    <inertial>" and lines[at + 2].startswith("      <origin ")
    at = lines.index('  <joint name="j" type="revolute">')
    assert lines[at + 1].startswith('    <dynamics damping="0" friction="0.25"/><parent ')
    assert "<visual><geometry><box size=\"1 1 1\"/></geometry></visual>" in out


@pytest.mark.parametrize(("links", "dynamics", "message"), [
    ({"empty": BOB}, {}, '<link name="empty"/> closes itself'),
    ({"massless": BOB}, {}, "link 'massless': <inertial> without <mass> or <inertia>"),
    ({"ghost": BOB}, {}, "link 'ghost' is not a top-level <link> of the file"),
    ({}, {"ghost": (0.0, 0.0)}, "joint 'ghost' is not a top-level <joint> of the file"),
])
def test_what_cannot_be_edited_is_an_input_error(links, dynamics, message):
    """A self-closing link, an inertial without a mass, a link or joint that is not in
    the file: InputErrors naming the element."""
    with pytest.raises(InputError) as error:
        edited_urdf(LINKS, links, dynamics)
    assert message in error.value.message


def test_urdf_bytes_keep_the_files_encoding_and_line_ends(tmp_path):
    """A file with a UTF-8 byte-order mark and CRLF line ends: the new bytes keep both
    and differ only in the values edited; a xacro input is its expansion edited."""
    text = sample("pendulum").read_text().replace("\n", "\r\n")
    path = tmp_path / "pendulum.urdf"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode())
    data = urdf_bytes(str(path), "ignored", {"bob": BOB}, {}, from_xacro=False)
    assert data.startswith(b"\xef\xbb\xbf")
    out = data[3:].decode()
    assert out.count("\r\n") == text.count("\r\n") and "\n" not in out.replace("\r\n", "")
    assert len(_changed_lines(text, out)) == 3
    expanded = sample("two_link_arm").read_text()
    xacro = urdf_bytes(str(path), expanded, {"link1": BOB}, {}, from_xacro=True)
    assert xacro == edited_urdf(expanded, {"link1": BOB}, {}).encode()
    assert _inertial(xacro.decode(), "link1")[0] == BOB.mass


def test_rotor_file_reads_back(tmp_path):
    """tomllib reads each joint's armature and (where given) offset, keys quoted when
    they need it; the header names the source; robodyn's rotor reader gives the same
    armature and offsets."""
    armature = {"shoulder": 0.0125, "odd name \"x\"": 2e-7, "wrist": 1.0}
    offsets = {"shoulder": -0.05, "odd name \"x\"": 0.0}
    text = rotors_text("run1.csv, run2.csv", armature, offsets)
    assert text.splitlines()[1].endswith("identified from run1.csv, run2.csv")
    assert '["odd name \\"x\\""]' in text and "[shoulder]" in text
    table = tomllib.loads(text)
    assert table == {"shoulder": {"armature": 0.0125, "offset": -0.05},
                     "odd name \"x\"": {"armature": 2e-7, "offset": 0.0},
                     "wrist": {"armature": 1.0}}
    path = tmp_path / "rotors.toml"
    path.write_text(text)
    read, friction = load_rotors(str(path))
    assert read == armature
    assert friction["shoulder"]["offset"] == -0.05 and "wrist" not in friction
