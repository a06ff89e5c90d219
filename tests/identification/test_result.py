"""The identification record (`Identification`, `clean`): its JSON form read back with
json.loads (no NaN or infinity reaches it), each part where the renderers look for it,
and the standard errors attached by `with_spreads`."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from robodyn.identification.result import (
    BaseParameter,
    Identification,
    JointValues,
    LinkValues,
    Residuals,
    clean,
)
from robodyn.identification.uncertainty import JointSpread, LinkSpread, Spread


def _residuals(samples: int, scale: float) -> Residuals:
    """Shoulder measured, elbow not (NaN)."""
    return Residuals(samples, np.array([1.0, np.nan]) * scale, np.array([2.0, np.nan]) * scale,
                     np.array([0.5, np.nan]) * scale, np.array([0.8, np.nan]) * scale)


def _identification() -> Identification:
    joints = [JointValues("shoulder", 0.05, (0.1, 0.12), (0.2, 0.25), (0.0, 0.01), (0.0, 0.0)),
              JointValues("elbow", math.nan, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0))]
    links = [LinkValues("link1", (1.0, 1.1), ((1.0, 0.0, 0.0), (0.98, 0.0, 0.01)),
                        ((0.001, 0.001, 0.001), (0.0009, 0.001, 0.0012)), 1e-4, ("tip",))]
    base = [BaseParameter("m:link1 + m:link2", 1.5, 1.52, 0.01, 1.51, True),
            BaseParameter("Izz:link2", 0.0005, 0.0004, math.inf, 0.0005, False)]
    return Identification("two_link_arm", "arm.urdf", ["a.csv", "b.csv"], "b.csv",
                          ["shoulder", "elbow"], _residuals(700, 1.0), _residuals(300, 2.0),
                          joints, links, base, math.inf, 0.01, "clarabel",
                          outputs={"urdf": "out.urdf", "rotors": None},
                          notes=["chose λ"], seconds=1.23456,
                          prior_grid=(0.001, 0.01, 0.1), prior_errors=(0.3, 0.2, math.nan),
                          prior_rule="smallest validation error")


def test_clean_turns_numpy_and_non_finite_values_into_json():
    """Arrays and tuples → lists, NaN and ±inf → None, numpy scalars and bools → Python's,
    mapping keys → strings, any other sequence → a list; json.dumps refuses none of it."""
    value = {"a": np.array([1.0, np.nan, np.inf]), 2: (np.float32(0.5), np.bool_(True)),
             "n": [np.float64(-np.inf), 3, "x", None], "r": range(2)}
    cleaned = clean(value)
    assert cleaned == {"a": [1.0, None, None], "2": [0.5, True], "n": [None, 3, "x", None],
                       "r": [0, 1]}
    assert type(cleaned["2"][1]) is bool and type(cleaned["2"][0]) is float
    json.dumps(cleaned, allow_nan=False)


def test_the_json_form_reads_back_with_every_part_in_place():
    """as_dict through json (no NaN allowed): command and sources, per-joint residuals
    with None where a joint is not measured, the joints and links, the base parameters
    (an infinite standard error as None), the prior and the rounded time."""
    record = json.loads(json.dumps(_identification().as_dict(), allow_nan=False))
    assert record["command"] == "identify" and record["robot"] == "two_link_arm"
    assert record["runs"] == ["a.csv", "b.csv"] and record["validation"] == "b.csv"
    assert record["fit"]["samples"] == 700 and record["holdout"]["samples"] == 300
    assert record["holdout"]["per_joint"] == [
        {"joint": "shoulder", "rms_before": 2.0, "peak_before": 4.0, "rms_after": 1.0,
         "peak_after": 1.6},
        {"joint": "elbow", "rms_before": None, "peak_before": None, "rms_after": None,
         "peak_after": None}]
    shoulder, elbow = record["joints"]
    assert shoulder == {"name": "shoulder", "noise": 0.05, "viscous": [0.1, 0.12],
                        "coulomb": [0.2, 0.25], "armature": [0.0, 0.01], "offset": [0.0, 0.0],
                        "standard_error": None, "determined": None}
    assert elbow["noise"] is None
    link = record["links"][0]
    assert link["com"] == [[1.0, 0.0, 0.0], [0.98, 0.0, 0.01]] and link["carries"] == ["tip"]
    assert link["standard_error"] is None and link["least_eigenvalue"] == 1e-4
    assert record["base_parameters"][1] == {
        "words": "Izz:link2", "prior": 0.0005, "least_squares": 0.0004,
        "standard_error": None, "consistent": 0.0005, "determined": False}
    assert record["condition_number"] is None
    assert record["prior"] == {"weight": 0.01, "grid": [0.001, 0.01, 0.1],
                               "validation_errors": [0.3, 0.2, None],
                               "rule": "smallest validation error"}
    assert record["prior_weight"] == 0.01 and record["solver"] == "clarabel"
    assert record["outputs"] == {"urdf": "out.urdf", "rotors": None}
    assert record["notes"] == ["chose λ"] and record["seconds"] == 1.235


def test_spreads_give_scalars_for_scalars_and_lists_for_vectors():
    """with_spreads: a link's mass error is a number, its COM and principal moments' are
    lists; a joint with a spread gets its four; a joint left out of the mapping keeps
    none; the original record is unchanged."""
    original = _identification()
    link = LinkSpread(Spread((0.02,), (True,)), Spread((0.001, np.nan, 0.002), (True, False, True)),
                      Spread((1e-5, 2e-5, 3e-5), (False, False, True)))
    one = Spread((0.01,), (True,))
    joint = JointSpread(one, Spread((0.03,), (False,)), one, one)
    spread = original.with_spreads([link], {"shoulder": joint})
    record = json.loads(json.dumps(spread.as_dict(), allow_nan=False))
    errors, determined = record["links"][0]["standard_error"], record["links"][0]["determined"]
    assert errors == {"mass": 0.02, "com": [0.001, None, 0.002],
                      "principal": [1e-5, 2e-5, 3e-5]}
    assert determined == {"mass": True, "com": [True, False, True],
                          "principal": [False, False, True]}
    shoulder, elbow = record["joints"]
    assert shoulder["standard_error"] == {"viscous": 0.01, "coulomb": 0.03, "armature": 0.01,
                                          "offset": 0.01}
    assert shoulder["determined"]["coulomb"] is False
    assert elbow["standard_error"] is None and elbow["determined"] is None
    assert original.links[0].spread is None and original.joint_values[0].spread is None


def test_spreads_must_cover_every_link():
    """One spread per link, no fewer: a missing one is an error, not a silent drop."""
    with pytest.raises(ValueError):
        _identification().with_spreads([], {})
