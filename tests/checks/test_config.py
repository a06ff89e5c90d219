"""`[tool.robodyn]`: where the pyproject.toml is searched for (upward, stopping at a
repository root or a folder of another user), every value's type check, and the way the
settings become CheckOptions (the same bounds as the command line)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from robodyn.checks import config as C
from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES
from robodyn.errors import InputError

ROBODYN = "[tool.robodyn]\nsamples = 3\n"


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    """tmp_path/repo (a repository root) with the files given, relative to it; the
    deepest folder named "start" (made if absent) is returned."""
    root = tmp_path / "repo"
    (root / ".git").mkdir(parents=True)
    for relative, text in files.items():
        (root / relative).parent.mkdir(parents=True, exist_ok=True)
        (root / relative).write_text(text)
    start = root / "a" / "b" / "start"
    start.mkdir(parents=True, exist_ok=True)
    return start


def test_the_nearest_pyproject_with_a_robodyn_table_is_found(tmp_path):
    """Searching upward, a pyproject.toml without [tool.robodyn] is passed over and the
    next one up that has it is the answer; one at the start itself wins over both."""
    start = _tree(tmp_path, {"a/pyproject.toml": ROBODYN,
                             "a/b/pyproject.toml": "[tool.black]\nline-length = 90\n"})
    assert C.find_pyproject(start) == tmp_path / "repo" / "a" / "pyproject.toml"
    (start / "pyproject.toml").write_text(ROBODYN)
    assert C.find_pyproject(start) == start / "pyproject.toml"


def test_the_search_stops_at_the_repository_root(tmp_path):
    """A folder holding .git is the last one searched: its own pyproject.toml counts, one
    above it never does."""
    start = _tree(tmp_path, {})
    (tmp_path / "pyproject.toml").write_text(ROBODYN)  # above the repository
    assert C.find_pyproject(start) is None
    (tmp_path / "repo" / "pyproject.toml").write_text(ROBODYN)
    assert C.find_pyproject(start) == tmp_path / "repo" / "pyproject.toml"


def test_ownership_is_the_current_users(tmp_path, monkeypatch):
    """`_owned` is true for the user's own folder, false when another uid owns it and for
    a path that does not exist."""
    assert C._owned(tmp_path)
    assert not C._owned(tmp_path / "missing")
    owner = os.stat(tmp_path).st_uid
    monkeypatch.setattr(os, "getuid", lambda: owner + 1)
    assert not C._owned(tmp_path)


def test_files_and_folders_of_another_user_are_not_trusted(tmp_path, monkeypatch):
    """Another user's pyproject.toml is passed over (the search goes on upward); another
    user's folder ends the search, whatever lies in or above it."""
    start = _tree(tmp_path, {"a/pyproject.toml": ROBODYN, "a/b/pyproject.toml": ROBODYN})
    foreign: set[Path] = {start.parent / "pyproject.toml"}
    owned = C._owned
    monkeypatch.setattr(C, "_owned", lambda path: path not in foreign and owned(path))
    assert C.find_pyproject(start) == tmp_path / "repo" / "a" / "pyproject.toml"
    foreign.add(start.parent)
    assert C.find_pyproject(start) is None


def test_invalid_toml_on_the_way_is_an_error(tmp_path):
    """A pyproject.toml that is not TOML stops the search with an InputError naming it
    (robodyn cannot tell whether it meant to configure robodyn)."""
    start = _tree(tmp_path, {"a/pyproject.toml": ROBODYN, "a/b/pyproject.toml": "[tool\n"})
    with pytest.raises(InputError, match="not valid TOML") as caught:
        C.find_pyproject(start)
    assert str(start.parent / "pyproject.toml") in caught.value.message
    assert "--no-config" in (caught.value.hint or "")


def _load(tmp_path: Path, text: str) -> dict:  # type: ignore[type-arg]
    path = tmp_path / "pyproject.toml"
    path.write_text(text)
    return C.load_config(path)


def test_values_are_read_by_field_with_either_spelling(tmp_path):
    """Dashed and underscored keys both map to the CheckOptions field; an integer for a
    float setting becomes a float; lists of rules are expanded to codes."""
    settings = _load(tmp_path, '[tool.robodyn]\ndrift_limit = 2\ncondition-limit = 1e8\n'
                     'lock = ["finger"]\nignore = ["U006", "payload"]\nbase = "floating"\n')
    assert settings == {"drift_limit": 2.0, "condition_limit": 1e8, "lock": ["finger"],
                        "ignore": {"U006", "P001", "P002", "P003"}, "base": "floating"}
    assert type(settings["drift_limit"]) is float


@pytest.mark.parametrize("line, words", [
    ("samples = true", "samples = True: expected int"),
    ("samples = 2.5", "samples = 2.5: expected int"),
    ("dt = true", "dt = True: expected float"),
    ('dt = "0.001"', "dt = '0.001': expected float"),
    ("select = \"inertia\"", "select = 'inertia': expected list"),
    ("lock = [1, 2]", "lock: expected a list of strings"),
    ("duration = inf", "duration = inf: expected a finite number"),
    ("drift-limit = nan", "drift-limit = nan: expected a finite number"),
    ("per-file-ignores = [\"U\"]", "expected dict"),
    ('per-file-ignores = { "x/*.urdf" = "U" }',
     'per-file-ignores "x/*.urdf": expected a list of rules'),
    ('per-file-ignores = { "x/*.urdf" = ["Q9"] }', "names an unknown rule 'Q9'"),
    ("robodyn = 3", "[tool.robodyn] is not a table"),
])
def test_each_bad_value_is_an_error_naming_file_key_and_value(tmp_path, line, words):
    """A value of the wrong type, a non-finite number, a list that is not of strings, a
    per-file-ignores entry that is no list or names no rule: an InputError naming the
    file and what is wrong."""
    text = f"[tool]\n{line}\n" if line.startswith("robodyn") else f"[tool.robodyn]\n{line}\n"
    with pytest.raises(InputError) as caught:
        _load(tmp_path, text)
    message = caught.value.message
    assert message.startswith(f"{tmp_path / 'pyproject.toml'}: ") and words in message
    assert "\n" not in message


def test_a_tool_that_is_no_table_and_an_oversized_file_are_errors(tmp_path):
    """`tool = 3` is refused as no table; a file over MAX_CONFIG_BYTES is not read."""
    with pytest.raises(InputError, match="'tool' is not a table"):
        _load(tmp_path, "tool = 3\n")
    with pytest.raises(InputError, match=f"more than the {C.MAX_CONFIG_BYTES}"):
        _load(tmp_path, "# " + "x" * C.MAX_CONFIG_BYTES + "\n")


def test_every_key_names_a_checkoptions_field_of_its_type():
    """KEYS maps each key to a real CheckOptions field (density bounds to the range)."""
    fields = CheckOptions.__dataclass_fields__
    for key, (name, _) in C.KEYS.items():
        if name in ("density_min", "density_max"):
            continue
        assert name in fields or name == "fail_on", key
        assert key == name.replace("_", "-")


def test_settings_become_options_and_the_fail_on(tmp_path):
    """option_fields pops fail-on, joins density-min with the default density-max, turns
    rule sets into frozensets and lists into tuples, and CheckOptions takes the result."""
    settings = _load(tmp_path, '[tool.robodyn]\nfail-on = "never"\ndensity-min = 50\n'
                     'select = ["I001"]\nlock = ["a", "b"]\ncontacts = ["foot"]\n'
                     'base = "floating"\n')
    fields, fail_on = C.option_fields(settings)
    assert fail_on == "never" and "fail_on" not in fields
    default_high = CheckOptions().density_range[1]
    assert fields["density_range"] == (50.0, default_high)
    assert fields["select"] == frozenset({"I001"}) and isinstance(fields["select"], frozenset)
    assert fields["lock"] == ("a", "b") and fields["contacts"] == ("foot",)
    options = CheckOptions(**fields)
    assert options.density_range == (50.0, default_high) and options.lock == ("a", "b")
    assert C.option_fields({"density_max": 900.0})[0]["density_range"] == (
        CheckOptions().density_range[0], 900.0)
    assert C.option_fields({}) == ({}, None)


def test_a_bad_fail_on_and_out_of_bounds_values_are_refused(tmp_path):
    """fail-on other than error, warning or never is an InputError; a value of the right
    type but out of bounds is refused by CheckOptions with the command line's bounds."""
    with pytest.raises(InputError, match="fail-on = 'warnings': use error, warning or never"):
        C.option_fields({"fail_on": "warnings"})
    fields, _ = C.option_fields(_load(tmp_path, "[tool.robodyn]\nsamples = 0\n"))
    with pytest.raises(InputError, match="check setting samples = 0: expected from 1"):
        CheckOptions(**fields)
    assert set(C.option_fields({"ignore": list(RULES)})[0]["ignore"]) == set(RULES)


def test_a_bad_fail_on_in_the_file_is_refused_naming_the_file(tmp_path):
    """load_config refuses a fail-on that is not error, warning or never, naming the
    pyproject.toml it is in, as every other bad setting is."""
    with pytest.raises(InputError, match=r"pyproject\.toml: \[tool\.robodyn\] fail-on = "
                                         "'warnings': use error, warning, never"):
        _load(tmp_path, '[tool.robodyn]\nfail-on = "warnings"\n')
    assert _load(tmp_path, '[tool.robodyn]\nfail-on = "never"\n')["fail_on"] == "never"
