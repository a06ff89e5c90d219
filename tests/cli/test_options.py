"""cli/options.py: each shared decorator on a throwaway click command, run by CliRunner:
the record it hands on holds what was typed (and the defaults when nothing was), the
options it adds are those asked for, and malformed values are usage errors (exit 2)
naming the value. (tests/cli/test_typed_options.py pins the state, load and output
records' frozenness and that no command takes a dict.)"""

from __future__ import annotations

import click
import pytest
from click.testing import CliRunner

from robodyn.calc.options import BaseOptions, ContactOptions, SourceOptions, StanceOptions
from robodyn.cli.options import (
    body_options,
    gather,
    lock_items,
    lock_option,
    robot_argument,
    source_options,
    wrench_options,
)


def _run(command: click.Command, args: list[str]):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(command, args, catch_exceptions=False)


def _options(command: click.Command) -> set[str]:
    """The long flags a command has."""
    return {opt for param in command.params for opt in param.opts if opt.startswith("--")}


def test_gather_hands_on_one_record_and_the_rest_untouched():
    """`gather` pops its names from the parameters (None for those the command lacks),
    builds the record from them, and passes every other parameter on as it was."""
    calls = []

    @gather("pair", lambda a, b: (a, b), ("a", "b"))
    def command(x: int, pair: tuple) -> tuple:
        calls.append((x, pair))
        return pair

    assert command(x=1, a="A") == ("A", None)
    assert calls == [(1, ("A", None))]
    assert command.__name__ == "command"  # functools.wraps: click names the command so


@pytest.mark.parametrize("values, expected", [
    (("a",), {"a": None}),
    (("a, b=10 mm", "c = 2 deg"), {"a": None, "b": "10 mm", "c": "2 deg"}),
    ((" , a,,", "b="), {"a": None, "b": ""}),
    ((), {}),
])
def test_lock_items_read_names_and_optional_values(values, expected):
    """--lock values, comma-separated and repeated, become {joint: value as written or
    None}, blanks trimmed and empty parts skipped, in the order given."""
    items = lock_items(values)
    assert items == expected and list(items) == list(expected)


def test_a_joint_locked_twice_is_a_bad_parameter():
    """The same joint twice (in one value or across two) names it and --lock."""
    for values in (("a,b,a",), ("a=1", " a ")):
        with pytest.raises(click.BadParameter) as raised:
            lock_items(values)
        assert raised.value.message == "joint 'a' is given twice"
        assert raised.value.param_hint == "--lock"


def test_lock_option_is_repeatable():
    """--lock given twice reaches the command as both values, in order."""
    @click.command()
    @lock_option("hold", metavar="JOINT[=VALUE]")
    def command(lock: tuple[str, ...]) -> None:
        click.echo(repr(lock_items(lock)))

    result = _run(command, ["--lock", "a=1 deg,b", "--lock", "c"])
    assert result.exit_code == 0
    assert result.output.strip() == repr({"a": "1 deg", "b": None, "c": None})


def _sources_command(seen: dict) -> click.Command:  # type: ignore[type-arg]
    @click.command()
    @robot_argument(required=False)
    def command(robot: str | None, sources: SourceOptions) -> None:
        seen.update(robot=robot, sources=sources)
    return command


def test_robot_argument_and_its_sources():
    """ROBOT, --xacro-arg NAME:=VALUE and --package-path NAME=DIR (repeatable) become the
    robot and one SourceOptions of {name: value} maps; none given: empty maps."""
    seen: dict = {}
    command = _sources_command(seen)
    result = _run(command, ["arm.urdf.xacro", "--xacro-arg", "prefix:=left_",
                            "--xacro-arg", " gripper :=", "--package-path", "arm=/opt/arm",
                            "--package-path", "x=a=b"])
    assert result.exit_code == 0, result.output
    assert seen["robot"] == "arm.urdf.xacro"
    assert isinstance(seen["sources"], SourceOptions)
    assert dict(seen["sources"].xacro_args) == {"prefix": "left_", "gripper": ""}
    assert dict(seen["sources"].package_paths) == {"arm": "/opt/arm", "x": "a=b"}
    assert _run(command, []).exit_code == 0
    assert seen["robot"] is None and dict(seen["sources"].xacro_args) == {}
    assert dict(seen["sources"].package_paths) == {}


@pytest.mark.parametrize("args, message", [
    (["--xacro-arg", "prefix=left"], "'prefix=left': expected NAME:=VALUE"),
    (["--xacro-arg", ":=left"], "':=left': expected NAME:=VALUE"),
    (["--package-path", "arm"], "'arm': expected NAME=DIR"),
    (["--package-path", "arm="], "'arm=': expected NAME=DIR"),
    (["--package-path", " =/opt"], "' =/opt': expected NAME=DIR"),
])
def test_malformed_source_pairs_are_usage_errors(args, message):
    """A pair without its separator, name or (for a folder) value: exit 2 naming it."""
    result = _run(_sources_command({}), args)
    assert result.exit_code == 2 and message in result.output


def test_the_robot_argument_is_required_unless_said():
    """robot_argument() makes ROBOT required (exit 2 without it), shown as ROBOT; with
    required=False it is [ROBOT]."""
    @click.command()
    @robot_argument()
    def command(robot: str, sources: SourceOptions) -> None:
        pass

    missing = _run(command, [])
    assert missing.exit_code == 2 and "Missing argument 'ROBOT'" in missing.output
    assert "Usage: command [OPTIONS] ROBOT" in _run(command, ["--help"]).output
    assert "Usage: command [OPTIONS] [ROBOT]" in _run(_sources_command({}), ["--help"]).output


def test_source_options_alone_give_sources():
    """source_options without a robot: the sources record alone."""
    seen = {}

    @click.command()
    @source_options
    def command(sources: SourceOptions) -> None:
        seen["sources"] = sources

    assert _run(command, ["--xacro-arg", "a:=1"]).exit_code == 0
    assert dict(seen["sources"].xacro_args) == {"a": "1"}


def _wrench_command(seen: dict, **kwargs) -> click.Command:  # type: ignore[no-untyped-def, type-arg]
    @click.command()
    @wrench_options(**kwargs)
    def command(wrench) -> None:  # type: ignore[no-untyped-def]
        seen["wrench"] = wrench
    return command


def test_wrench_options_and_their_reference():
    """--frame, --force, --moment as typed and the reference's default
    local-world-aligned; a renamed reference option fills the same field."""
    seen: dict = {}
    result = _run(_wrench_command(seen, frame_required=False),
                  ["--frame", "tool0", "--force", "0 0 10", "--moment", "1 2 3"])
    assert result.exit_code == 0
    wrench = seen["wrench"]
    assert (wrench.frame, wrench.force, wrench.moment, wrench.reference) == (
        "tool0", "0 0 10", "1 2 3", "local-world-aligned")
    renamed = _wrench_command(seen, frame_required=False, reference="--wrench-axes")
    assert "--wrench-axes" in _options(renamed) and "--reference" not in _options(renamed)
    assert _run(renamed, ["--wrench-axes", "world"]).exit_code == 0
    assert seen["wrench"].reference == "world" and seen["wrench"].frame is None


def test_wrench_options_refuse_a_missing_frame_and_an_unknown_reference():
    """A required --frame left out, or a reference not world/local/local-world-aligned:
    exit 2 naming the option."""
    required = _run(_wrench_command({}, frame_required=True), [])
    assert required.exit_code == 2 and "Missing option '--frame'" in required.output
    unknown = _run(_wrench_command({}, frame_required=False), ["--reference", "base"])
    assert unknown.exit_code == 2 and "'base' is not one of" in unknown.output


def _body_command(seen: dict, **kwargs) -> click.Command:  # type: ignore[no-untyped-def, type-arg]
    @click.command()
    @body_options(**kwargs)
    def command(base: BaseOptions, contacts: ContactOptions, stance: StanceOptions) -> None:
        seen.update(base=base, contacts=contacts, stance=stance)
    return command


@pytest.mark.parametrize("kwargs, extra", [
    ({}, {"--contact", "--friction-coefficient", "--contact-normal", "--srdf", "--stance"}),
    ({"twist": True, "acceleration": True, "contacts": False, "stance": False},
     {"--base-twist", "--base-acc"}),
    ({"contacts": False}, {"--srdf", "--stance"}),
])
def test_body_options_add_what_is_asked(kwargs, extra):
    """--base and --base-pose always; twist, acceleration, contacts and stance only when
    asked."""
    assert _options(_body_command({}, **kwargs)) == {"--base", "--base-pose"} | extra


def test_body_options_build_base_contacts_and_stance():
    """The records hold what was typed; contacts without their own @normal get
    --contact-normal's; μ defaults to 0.5."""
    seen: dict = {}
    command = _body_command(seen, twist=True, acceleration=True)
    result = _run(command, ["--base", "floating", "--base-pose", "0 0 1 0 0 0",
                            "--base-twist", "1 0 0 0 0 0", "--base-acc", "0 0 0 0 0 1",
                            "--contact", "FL_foot", "--contact", "FR_foot@0,1,0",
                            "--contact-normal", "0 0.6 0.8", "--srdf", "a.srdf",
                            "--stance", "stand"])
    assert result.exit_code == 0, result.output
    base = seen["base"]
    assert (base.base, base.base_pose, base.base_twist, base.base_acc) == (
        "floating", "0 0 1 0 0 0", "1 0 0 0 0 0", "0 0 0 0 0 1")
    assert seen["contacts"] == ContactOptions(("FL_foot@0,0.6,0.8", "FR_foot@0,1,0"), 0.5)
    assert (seen["stance"].srdf, seen["stance"].stance) == ("a.srdf", "stand")
    assert _run(command, []).exit_code == 0
    assert seen["base"].base is None and seen["contacts"] == ContactOptions((), 0.5)
    assert seen["stance"].srdf is None


def test_a_negative_friction_coefficient_is_refused():
    """μ below 0 is a usage error naming the option."""
    result = _run(_body_command({}), ["--friction-coefficient", "-0.1"])
    assert result.exit_code == 2 and "--friction-coefficient" in result.output


def test_the_srdf_help_names_the_commands_positions():
    """--srdf's help says which option overrides the stance's joint positions."""
    command = _body_command({}, q="--hold")
    (srdf,) = [p for p in command.params if p.name == "srdf"]
    assert "(--hold and --base-pose override it)" in (srdf.help or "")
