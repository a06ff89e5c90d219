"""Loading URDFs: by path or name, the cache, agreement with Pinocchio, the corpus."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

from robodyn import loading
from robodyn.errors import InputError, RobodynError, URDFError
from robodyn.loading import load_description
from robodyn.model import build_model
from robodyn.samples import sample_robots

from support import corpus_dir, sample


def test_bundled_robots_are_addressable_by_name():
    """The four sample robots are found by name, installed or from a checkout."""
    assert {"pendulum", "two_link_arm", "ir6", "scara"} <= set(sample_robots())
    assert load_description("ir6").name == "ir6"


def test_unknown_robot_lists_the_bundled_ones():
    """A ROBOT that is neither a file nor a sample is an input error listing the samples."""
    with pytest.raises(InputError, match=r"bundled robots: .*ir6"):
        load_description("no_such_robot")


def test_name_and_path_give_the_same_description():
    """Loading by name and by path gives equal descriptions."""
    assert load_description("scara") == load_description(str(sample("scara")))


def test_cached_load_equals_fresh_parse(tmp_path, monkeypatch):
    """A description read back from the cache equals one parsed anew, text included."""
    monkeypatch.setenv("ROBODYN_CACHE_DIR", str(tmp_path))
    fresh = load_description("ir6", use_cache=False)
    load_description("ir6")  # writes the cache
    assert list(tmp_path.rglob("*.json"))
    cached = load_description("ir6")
    assert cached == fresh and cached.text == fresh.text


def test_changed_file_is_parsed_anew(tmp_path, monkeypatch):
    """Editing a file changes its digest, so the cache never serves stale data."""
    monkeypatch.setenv("ROBODYN_CACHE_DIR", str(tmp_path / "cache"))
    urdf = tmp_path / "p.urdf"
    urdf.write_text(sample("pendulum").read_text())
    assert load_description(str(urdf)).link("bob").inertial.mass == 1.0
    urdf.write_text(sample("pendulum").read_text().replace('<mass value="1.0"/>',
                                                           '<mass value="1.5"/>'))
    assert load_description(str(urdf)).link("bob").inertial.mass == 1.5


def test_cache_is_keyed_by_the_parsing_code(tmp_path, monkeypatch):
    """A change to robodyn's parsing code gives new cache keys: no stale acceptance."""
    monkeypatch.setenv("ROBODYN_CACHE_DIR", str(tmp_path))
    before = loading._cache_file("0" * 64)
    monkeypatch.setattr(loading, "_parser_digest", lambda: "changed")
    assert loading._cache_file("0" * 64) != before


def test_lenient_load_drops_a_broken_mimic_and_is_never_cached(tmp_path, monkeypatch):
    """A mimic of a missing joint: strict loads refuse it even after a lenient load."""
    monkeypatch.setenv("ROBODYN_CACHE_DIR", str(tmp_path / "cache"))
    urdf = tmp_path / "mimic.urdf"
    urdf.write_text(sample("two_link_arm").read_text().replace(
        '<axis xyz="0 -1 0"/>\n    <limit lower="-3.14159" upper="3.14159" effort="20"',
        '<axis xyz="0 -1 0"/>\n    <mimic joint="ghost"/>\n    <limit lower="-3.14159" '
        'upper="3.14159" effort="20"'))
    lenient = load_description(str(urdf), lenient=True)
    assert lenient.joint("elbow").mimic is None
    assert not list((tmp_path / "cache").rglob("*.json"))
    with pytest.raises(URDFError, match="mimics 'ghost', which does not exist"):
        load_description(str(urdf))


def test_corrupt_cache_is_ignored(tmp_path, monkeypatch):
    """A cache file that is not valid JSON is ignored and the file parsed."""
    monkeypatch.setenv("ROBODYN_CACHE_DIR", str(tmp_path))
    data = sample("pendulum").read_bytes()
    target = loading._cache_file(hashlib.sha256(data).hexdigest())
    target.parent.mkdir(parents=True)
    target.write_text("{not json")
    assert load_description("pendulum").name == "pendulum"
    json.loads(target.read_text())  # rewritten whole


def test_loading_leaves_the_file_untouched(tmp_path):
    """Inputs are never modified: the bytes and mtime stay the same."""
    urdf = tmp_path / "arm.urdf"
    urdf.write_bytes(sample("ir6").read_bytes())
    before = (urdf.read_bytes(), urdf.stat().st_mtime_ns)
    load_description(str(urdf), use_cache=False)
    assert (urdf.read_bytes(), urdf.stat().st_mtime_ns) == before


@pytest.mark.parametrize("content, message", [
    (b"\xff\xfe<robot/>", "not UTF-8"),
    (b"<robot name='r'><link name='a'/><link name='a'/></robot>", "defined twice"),
])
def test_bad_files_raise_urdf_errors(tmp_path, content, message):
    """Undecodable or invalid files raise a URDFError naming the file."""
    urdf = tmp_path / "bad.urdf"
    urdf.write_bytes(content)
    with pytest.raises(URDFError, match=message) as caught:
        load_description(str(urdf), use_cache=False)
    assert str(urdf) in str(caught.value)


def test_declared_latin1_encoding_is_honoured(tmp_path):
    """A file declaring ISO-8859-1 loads like its UTF-8 twin."""
    text = sample("pendulum").read_text().replace('<?xml version="1.0"?>',
                                                  '<?xml version="1.0" encoding="ISO-8859-1"?>')
    urdf = tmp_path / "latin1.urdf"
    urdf.write_bytes(text.replace("A one-link", "A one-link \u00e9").encode("latin-1"))
    assert load_description(str(urdf)).joint("pivot") == load_description("pendulum").joint(
        "pivot")


def test_directory_and_oversized_file_are_refused(tmp_path, monkeypatch):
    """A folder is not a file; a file past the size limit is refused before reading."""
    with pytest.raises(URDFError, match="not a file"):
        load_description(str(tmp_path))
    urdf = tmp_path / "big.urdf"
    urdf.write_bytes(sample("pendulum").read_bytes())
    monkeypatch.setattr("robodyn.urdf_xml.MAX_BYTES", 100)
    with pytest.raises(URDFError, match="exceeds 100 bytes"):
        load_description(str(urdf), use_cache=False)


@pytest.mark.parametrize("name", ["pendulum", "two_link_arm", "ir6", "scara"])
def test_description_agrees_with_pinocchio(name):
    """Mass, limits, damping and friction as robodyn read them equal Pinocchio's parse."""
    robot = build_model(load_description(name))
    description = robot.description
    masses = sum(link.inertial.mass for link in description.links if link.inertial)
    every_body = sum(inertia.mass for inertia in robot.model.inertias)  # the world's too
    assert every_body == pytest.approx(masses, rel=1e-14)
    for joint in robot.joints:
        urdf = description.joint(joint.name)
        assert robot.model.effortLimit[joint.idx_v] == urdf.effort
        assert robot.model.velocityLimit[joint.idx_v] == urdf.velocity
        assert robot.model.damping[joint.idx_v] == urdf.damping
        assert robot.model.friction[joint.idx_v] == urdf.friction
        if urdf.type != "continuous":
            assert robot.model.lowerPositionLimit[joint.idx_q] == urdf.lower


def test_inertial_pose_round_trips_rpy():
    """An inertial rpy of (π/2, 0, 0) survives yourdfpy's matrix and the conversion."""
    inertial = load_description("ir6").link("wrist_1_link").inertial
    np.testing.assert_allclose(inertial.origin.rpy, (np.pi / 2, 0, 0), atol=1e-15)
    np.testing.assert_allclose(inertial.origin.xyz, (0, 0.06, 0))


def test_every_element_keeps_its_line():
    """Links, joints and inertials carry the line they stand on in the file."""
    description = load_description("pendulum")
    lines = sample("pendulum").read_text().splitlines()
    joint = description.joint("pivot")
    assert '<joint name="pivot"' in lines[joint.line - 1]
    assert "<inertial>" in lines[description.link("bob").inertial.line - 1]


def corpus_files() -> list[Path]:
    return sorted(corpus_dir().rglob("*.urdf"))


def test_corpus_is_present():
    """The example-robot-data package ships its ~69 URDFs (a test dependency)."""
    assert len(corpus_files()) >= 60


@pytest.mark.parametrize("path", corpus_files(), ids=lambda p: p.name)
def test_every_corpus_urdf_loads_or_fails_cleanly(path):
    """Each real URDF builds a model or raises a RobodynError: nothing else escapes."""
    try:
        build_model(load_description(str(path)))
    except RobodynError as exc:
        assert str(path) in str(exc)
