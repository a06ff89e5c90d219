"""cli/settings.py: check's and report's settings merged from [tool.robodyn] and the
command line (which wins), called directly with records as the decorators build them, and
`command_line` inside a throwaway click command, held to the words typed and to a second
run of what it prints. Expected rule sets come from the rule table itself."""

from __future__ import annotations

import os
import shlex

import click
import pytest
from click.testing import CliRunner

from robodyn.calc.check_settings import CheckSettings
from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    SourceOptions,
    StanceOptions,
)
from robodyn.checks.options import CheckOptions
from robodyn.checks.rules import RULES
from robodyn.cli.options import source_options
from robodyn.cli.settings import (
    check_settings,
    check_settings_options,
    command_line,
    configured_settings,
    given,
    stance_options,
)
from robodyn.errors import InputError
from robodyn.model import Payload

CONFIG = """[tool.robodyn]
samples = 7
seed = 3
fail-on = "warning"
ignore = ["D013"]
lock = ["wrist"]
jobs = 2
"""


def _codes(prefix: str) -> set[str]:
    return {code for code in RULES if code.startswith(prefix)}


def _merged(settings: CheckSettings | None = None, load: LoadOptions | None = None,
            **records: object) -> tuple[CheckOptions, str, object]:
    """`check_settings` of these records, the others as the decorators make them empty."""
    return check_settings(settings or CheckSettings(), load or LoadOptions(),
                          records.get("sources", SourceOptions()),
                          records.get("base", BaseOptions()),
                          records.get("contacts", ContactOptions()),
                          records.get("stance", StanceOptions()))


@pytest.fixture
def configured(tmp_path):  # type: ignore[no-untyped-def]
    """A project folder (the working directory, a repository root) with [tool.robodyn]."""
    (tmp_path / ".git").mkdir()
    (tmp_path / "pyproject.toml").write_text(CONFIG)
    return tmp_path / "pyproject.toml"


def test_given_prefers_the_command_lines_value_even_when_falsy():
    """None means not given; 0, False and "" are values given."""
    assert given(None, 5) == 5
    assert given(0, 5) == 0 and given(False, True) is False and given("", "x") == ""


def test_without_a_configuration_the_defaults_hold(tmp_path):
    """No pyproject.toml up to the repository root: CheckOptions' defaults (jobs as
    asked), no fail-on, no file."""
    (tmp_path / ".git").mkdir()
    options, fail_on, found = configured_settings(CheckSettings(), jobs=3)
    assert options == CheckOptions(jobs=3) and fail_on is None and found is None


def test_the_configuration_found_upward_is_read(configured, tmp_path):
    """From a subfolder, [tool.robodyn] of the root's pyproject.toml is read: its
    values, its fail-on, its jobs over the one offered, and the file."""
    os.chdir(tmp_path / ".git")  # any folder below the file
    options, fail_on, found = configured_settings(CheckSettings(), jobs=5)
    assert found == configured and fail_on == "warning"
    assert (options.samples, options.seed, options.jobs) == (7, 3, 2)
    assert options.ignore == {"D013"} and options.lock == ("wrist",)


def test_no_config_ignores_it_and_config_names_another(configured, tmp_path):
    """--no-config reads nothing; --config reads the file it names, wherever it is."""
    options, fail_on, found = configured_settings(CheckSettings(no_config=True))
    assert options == CheckOptions() and (fail_on, found) == (None, None)
    other = tmp_path / "elsewhere.toml"
    other.write_text("[tool.robodyn]\nsamples = 99\n")
    options, fail_on, found = configured_settings(CheckSettings(config_path=str(other)))
    assert (options.samples, fail_on, found) == (99, None, other)


def test_a_broken_configuration_is_an_input_error_naming_it(tmp_path):
    """An unknown key in [tool.robodyn] stops the merge with an InputError naming the
    file and the key."""
    bad = tmp_path / "pyproject.toml"
    bad.write_text("[tool.robodyn]\nsampels = 3\n")
    with pytest.raises(InputError, match=r"pyproject\.toml: \[tool\.robodyn\] has an "
                                         r"unknown key 'sampels'"):
        configured_settings(CheckSettings(config_path=str(bad)))


def test_the_command_line_wins_over_the_configuration(configured):
    """Samples, seed, lock, fail-on and jobs typed replace the configured ones; --ignore
    adds to the configured ignores; --select (families and prefixes) replaces."""
    settings = CheckSettings(select=("I,D01",), ignore=("I001",), samples=40, seed=0,
                             lock=("a,b", "c"), fail_on="never", jobs=1)
    options, fail_on, found = _merged(settings)
    assert found == configured and fail_on == "never"
    assert (options.samples, options.seed, options.jobs) == (40, 0, 1)
    assert options.select == frozenset(_codes("I") | _codes("D01"))
    assert options.ignore == {"D013", "I001"}
    assert options.lock == ("a", "b", "c")


def test_what_the_command_line_leaves_out_is_configured(configured):
    """Nothing typed: the configured values, its fail-on, and jobs from the file."""
    options, fail_on, _ = _merged()
    assert (options.samples, options.seed, options.jobs, fail_on) == (7, 3, 2, "warning")
    assert options.lock == ("wrist",) and options.ignore == {"D013"}


def test_fail_on_and_jobs_defaults_without_configuration(tmp_path):
    """No fail-on anywhere: the command's default; no jobs anywhere: the CPUs, 1 to 8."""
    (tmp_path / ".git").mkdir()
    options, fail_on, _ = _merged()
    assert fail_on == "error" and options.jobs == max(1, min(os.cpu_count() or 1, 8))
    assert check_settings(CheckSettings(), LoadOptions(), SourceOptions(), BaseOptions(),
                          ContactOptions(), StanceOptions(), fail_on_default="never")[1] == (
        "never")


def test_loads_bodies_and_sources_reach_the_options(tmp_path):
    """--gravity with units becomes SI, --payload a Payload of its mass, frame and CoM;
    the floating base, contacts, μ, SRDF stance and sources pass on."""
    (tmp_path / ".git").mkdir()
    load = LoadOptions(gravity="0, 0, -981 cm/s^2", payload="500 g", payload_frame="tool0",
                       payload_com="0 0 100 mm")
    options, _, _ = _merged(
        load=load, base=BaseOptions("floating"),
        contacts=ContactOptions(("FL_foot", "FR_foot:6d"), 0.8),
        stance=StanceOptions("robot.srdf", "stand"),
        sources=SourceOptions({"prefix": "a_"}, {"arm": str(tmp_path)}))
    assert options.gravity == pytest.approx((0.0, 0.0, -9.81), abs=1e-12)
    assert options.payload == Payload(0.5, "tool0", pytest.approx((0.0, 0.0, 0.1)))
    assert (options.base, options.friction_coefficient) == ("floating", 0.8)
    assert options.contacts == ("FL_foot", "FR_foot:6d")
    assert (options.srdf, options.stance) == ("robot.srdf", "stand")
    assert dict(options.sources.xacro_args) == {"prefix": "a_"}
    assert {name: str(folder) for name, folder in options.sources.package_paths.items()} == {
        "arm": str(tmp_path)}


@pytest.mark.parametrize("settings, load, error, message", [
    (CheckSettings(select=("Z9",)), LoadOptions(), click.BadParameter,
     "no rule or family 'Z9'"),
    (CheckSettings(ignore=("I001,nonsense",)), LoadOptions(), click.BadParameter,
     "no rule or family 'nonsense'"),
    (CheckSettings(), LoadOptions(payload_com="0 0 1"), click.UsageError,
     "--payload-frame, --payload-com and --payload-inertia need --payload MASS"),
    (CheckSettings(), LoadOptions(gravity="0 0"), InputError, "--gravity"),
])
def test_bad_settings_are_refused_naming_the_option(tmp_path, settings, load, error,
                                                    message):
    """An unknown rule names itself (and --select/--ignore), a payload detail without a
    mass says what it needs, a gravity of two values names --gravity."""
    (tmp_path / ".git").mkdir()
    with pytest.raises(error) as raised:
        _merged(settings, load)
    assert message in raised.value.message
    if error is click.BadParameter:
        assert raised.value.param_hint in ("--select", "--ignore")


def _command(seen: list[str]) -> click.Command:
    """A command with an argument, pairs, a flag, a repeatable and a plain option."""
    @click.command("probe")
    @click.argument("robot")
    @source_options
    @click.option("--samples", "-n", type=int, default=16)
    @click.option("--lock", multiple=True)
    @click.option("--no-config", is_flag=True)
    @click.option("--format", "fmt", default="text")
    def probe(robot: str, sources: SourceOptions, samples: int, lock: tuple[str, ...],
              no_config: bool, fmt: str) -> None:
        seen.append(command_line())
    return probe


def test_command_line_is_what_was_typed_in_the_commands_order():
    """Only what the command line gave (no defaults), in the command's parameter order,
    each option by its longest flag, pairs as NAME:=VALUE or NAME=DIR, flags bare, and
    every word quoted for a shell."""
    seen: list[str] = []
    args = ["--lock", "a b", "-n", "3", "--no-config", "my robot.urdf", "--lock", "c",
            "--xacro-arg", "x:=1", "--package-path", "p=/opt/p"]
    result = CliRunner().invoke(_command(seen), args, catch_exceptions=False)
    assert result.exit_code == 0
    assert shlex.split(seen[0]) == [
        "robodyn", "probe", "my robot.urdf", "--xacro-arg", "x:=1", "--package-path",
        "p=/opt/p", "--samples", "3", "--lock", "a b", "--lock", "c", "--no-config"]


def test_command_line_runs_again_to_the_same_line():
    """The printed command, run again (less `robodyn`), prints itself."""
    seen: list[str] = []
    command = _command(seen)
    CliRunner().invoke(command, ["r.urdf", "--format", "json", "--lock", "x=1 deg",
                                 "--xacro-arg", "a:=b c"], catch_exceptions=False)
    words = shlex.split(seen[0])
    assert words[:2] == ["robodyn", "probe"]
    CliRunner().invoke(command, words[2:], catch_exceptions=False)
    assert seen[1] == seen[0]


def test_the_option_decorators_hand_on_settings_and_stance():
    """check_settings_options and stance_options build CheckSettings and the body records
    from what was typed; nothing typed: CheckSettings' defaults (no μ: None, so the
    configuration may give it)."""
    seen: dict = {}

    @click.command()
    @check_settings_options
    @click.option("--fail-on", default=None)
    @click.option("--jobs", type=int)
    @stance_options
    def command(settings: CheckSettings, base: BaseOptions, contacts: ContactOptions,
                stance: StanceOptions) -> None:
        seen.update(settings=settings, base=base, contacts=contacts, stance=stance)

    runner = CliRunner()
    result = runner.invoke(command, ["--select", "I", "--samples", "4", "--lock", "a,b",
                                     "--no-config", "--fail-on", "never", "--jobs", "3",
                                     "--base", "floating", "--contact", "foot",
                                     "--contact-normal", "0 0 1", "--srdf", "s.srdf"],
                           catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert seen["settings"] == CheckSettings(select=("I",), samples=4, lock=("a,b",),
                                             no_config=True, fail_on="never", jobs=3)
    assert seen["base"].base == "floating" and seen["stance"].srdf == "s.srdf"
    assert seen["contacts"] == ContactOptions(("foot@0,0,1",), None)
    assert runner.invoke(command, []).exit_code == 0
    assert seen["settings"] == CheckSettings() and seen["contacts"].friction_coefficient is None
    refused = runner.invoke(command, ["--dt", "0"])
    assert refused.exit_code == 2 and "--dt" in refused.output
