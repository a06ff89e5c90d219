"""Reading URDF text: hostile XML is refused, structural problems carry file and line."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.description.structure import structure_problems
from robodyn.description.xml import decode, parse_xml
from robodyn.errors import URDFError

LINK = '<link name="{0}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" ' \
       'iyy="1" iyz="0" izz="1"/></inertial></link>'


def robot(body: str, name: str = "r") -> bytes:
    return f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}\n</robot>\n'.encode()


def joint(name: str, parent: str, child: str, kind: str = "revolute", extra: str = "") -> str:
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
            f'{extra}</joint>')


def parse(data: bytes, path: str = "x.urdf"):
    return parse_xml(decode(data, path), path)


def problems(data: bytes) -> list[str]:
    return [str(p) for p in structure_problems(parse(data), "x.urdf")]


def test_external_entity_is_refused_without_reading_the_file(tmp_path):
    """An external entity pointing at a local file is refused; its contents never appear."""
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-CONTENTS")
    data = (f'<?xml version="1.0"?><!DOCTYPE robot [<!ENTITY x SYSTEM "file://{secret}">]>'
            '<robot name="r"><link name="&x;"/></robot>').encode()
    with pytest.raises(URDFError) as caught:
        parse(data, "evil.urdf")
    assert "TOP-SECRET" not in str(caught.value)
    assert "evil.urdf" in str(caught.value)


def test_entity_expansion_bomb_is_refused_quickly():
    """A billion-laughs document is refused unexpanded (at its DTD, not after expanding)."""
    entities = '<!ENTITY a0 "lol">' + "".join(
        f'<!ENTITY a{i} "{f"&a{i - 1};" * 10}">' for i in range(1, 10))
    data = (f'<?xml version="1.0"?><!DOCTYPE robot [{entities}]>'
            '<robot name="r"><link name="&a9;"/></robot>').encode()
    with pytest.raises(URDFError, match="DTDs, entities and XInclude are refused") as info:
        parse(data, "bomb.urdf")
    assert "lol" not in str(info.value)


def test_malformed_xml_names_the_line():
    """Broken XML is an error with the file and line lxml reports."""
    mismatch = r"x\.urdf:4: malformed XML: Opening and ending tag mismatch: link line 3"
    with pytest.raises(URDFError, match=mismatch):
        parse(b'<?xml version="1.0"?>\n<robot name="r">\n<link name="a">\n</robot>')


def test_root_must_be_robot():
    """A document whose root is not <robot> is refused."""
    with pytest.raises(URDFError, match="root element is <sdf>"):
        parse(b"<sdf/>")


@settings(max_examples=200, deadline=None)
@given(st.binary(max_size=400))
def test_arbitrary_bytes_never_raise_anything_but_urdf_error(data):
    """Any bytes at all either parse or raise URDFError: never another exception."""
    try:
        root = parse(data, "fuzz.urdf")
    except URDFError:
        return
    structure_problems(root, "fuzz.urdf")


def test_the_first_refused_declaration_is_the_one_named():
    """Of several DTD declarations, the error names the first in the document, at its line."""
    data = (b'<?xml version="1.0"?>\n<!-- a note -->\n<!NOTATION n SYSTEM "x">\n'
            b'<!DOCTYPE robot [<!ENTITY e "1">]>\n<robot name="r"/>')
    with pytest.raises(URDFError, match=r"x\.urdf:3: the document contains <!NOTATION"):
        parse(data)


@pytest.mark.parametrize(("text", "expected"), [
    ('<?xml version="1.0" encoding="UTF-8"?><robot name="encoding"/>',
     '<?xml version="1.0"?><robot name="encoding"/>'),
    ("<?xml version='1.0' encoding='latin-1' standalone='yes'?><robot/>",
     "<?xml version='1.0' standalone='yes'?><robot/>"),
    ('<?xml version="1.0"?><robot name="r" encoding="UTF-8"/>',
     '<?xml version="1.0"?><robot name="r" encoding="UTF-8"/>'),
    ('<robot name="encoding"/>', '<robot name="encoding"/>'),
    ('no markup, encoding="x"', 'no markup, encoding="x"'),
])
def test_only_the_declarations_encoding_is_dropped(text, expected):
    """The decoded text loses `encoding=…` of its XML declaration and nothing else."""
    assert decode(text.encode(), "x.urdf") == expected


def test_a_declaration_in_a_comment_is_refused_with_a_hint_that_says_so():
    """The DTD tokens are refused anywhere, comments too; the hint names the one found."""
    data = b'<?xml version="1.0"?>\n<!-- was: <!ENTITY x "1"> -->\n<robot name="r"/>'
    with pytest.raises(URDFError, match=r"x\.urdf:2: .*<!ENTITY.*remove the <!ENTITY …> "
                                         r"declaration \(refused even inside a comment\)"):
        parse(data)


PENDULUM_DECLARATION = '<?xml version="1.0"?>'


@pytest.mark.parametrize("head, line, says", [
    ('<?xml version="0.0"?>', 1, 'version="0.0"'),
    ('\n<?xml version="1.0"?>', 2, "after 1 blank line"),
    ('\n\n<?xml version="0.0" encoding="UTF-8"?>', 3, "after 2 blank lines and"),
    ('<?xml version="1.0"?>\n<?xml version="1.0"?>', 1, "followed by 1 more (line 2)"),
    ('<?xml version="1.0" standalone="maybe"?>', 1, 'standalone="maybe"'),
    ('<?xml version="1.0" flavour="urdf"?>', 1, "attributes XML does not allow"),
])
def test_irregular_declaration_is_read_with_a_warning(tmp_path, head, line, says):
    """pybullet_data's `<?xml version="0.0"?>` and a blank line before the declaration:
    read (urdfdom and Pinocchio do), one S014 warning at the declaration's line, and the
    same robot as the regular file: Pinocchio builds the text robodyn holds."""
    import numpy as np
    import pinocchio as pin

    import robodyn
    from robodyn.checks.options import CheckOptions
    from robodyn.checks.runner import check_file
    from robodyn.description.samples import samples_dir

    original = (samples_dir() / "pendulum.urdf").read_text()
    assert original.startswith(PENDULUM_DECLARATION)
    path = tmp_path / "irregular.urdf"
    path.write_text(head + original[len(PENDULUM_DECLARATION):])
    with pytest.raises(Exception, match=r"ersion|declaration|standalone"):  # lxml alone
        from lxml import etree
        etree.fromstring(path.read_bytes())
    robot_ = robodyn.load(str(path))
    description = robot_.model.description
    assert description.problems[0].rule == "S014"
    assert any("XML 1.0" in note for note in robot_.notes)
    model = pin.buildModelFromXML(description.text)
    assert model.nq == 1 and model.inertias[1].mass == pytest.approx(1.0)
    regular = robodyn.load(str(samples_dir() / "pendulum.urdf"))
    q = [0.7]
    assert np.allclose(robot_.gravity(q).columns[0].values,
                       regular.gravity(q).columns[0].values, rtol=0, atol=1e-12)
    (finding,) = [f for f in check_file(str(path), CheckOptions()) if f.rule.startswith("S")]
    assert (finding.rule, finding.severity.label, finding.line) == ("S014", "warning", line)
    assert says in finding.message and "XML 1.0" in finding.message
    for other in (f for f in check_file(str(path), CheckOptions()) if f.line):
        assert path.read_text().splitlines()[other.line - 1].strip(), other  # lines kept


def test_a_regular_declaration_is_no_finding():
    """`<?xml version='1.1' standalone="yes"?>` at the start, or none: no S014."""
    from robodyn.description.xml import declaration_problem

    for text in ("<?xml version='1.1' standalone=\"yes\"?>\n<robot/>", "<robot/>",
                 '<?xml version="1.0"?><robot/>'):
        assert declaration_problem(text, "x.urdf") is None


@pytest.mark.parametrize("codec", ["utf-16-le", "utf-16-be", "utf-32-le", "utf-32-be"])
def test_utf16_and_utf32_without_a_byte_order_mark_are_transcoded(codec):
    """UTF-16/32 without a BOM (its bytes are valid UTF-8 with NULs between) is decoded by
    how "<?" starts it, as the BOM variants are: the text Pinocchio builds has no NUL."""
    import pinocchio as pin

    from robodyn.description.samples import samples_dir

    original = (samples_dir() / "pendulum.urdf").read_text()
    declared = original.replace('<?xml version="1.0"?>',
                                f'<?xml version="1.0" encoding="{codec[:6].upper()}"?>', 1)
    text = decode(declared.encode(codec), "x.urdf")
    assert "\x00" not in text and text == original
    assert pin.buildModelFromXML(text).nq == 1
