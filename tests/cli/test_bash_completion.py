"""cli/bash_completion.py: bash's words split at "=" and ":" glued back for click, and each
answer cut to the part bash replaces, against the word boundaries worked out by hand.
(tests/cli/test_completion.py runs whole completions through the shells' protocol.)"""

from __future__ import annotations

import pytest
from click.shell_completion import BashComplete, CompletionItem, get_completion_class

from robodyn.cli import cli
from robodyn.cli.bash_completion import EqualsAwareBash


def _complete(monkeypatch, words: list[str], cword: int) -> tuple[EqualsAwareBash, tuple]:  # type: ignore[no-untyped-def]
    """The completer, and what it hands click, for COMP_WORDS `words` at COMP_CWORD."""
    monkeypatch.setenv("COMP_WORDS", " ".join(words))
    monkeypatch.setenv("COMP_CWORD", str(cword))
    complete = EqualsAwareBash(cli, {}, "robodyn", "_ROBODYN_COMPLETE")
    return complete, complete.get_completion_args()


def test_it_is_the_bash_completion_class():
    """Importing the module registers it for bash, in place of click's own."""
    assert get_completion_class("bash") is EqualsAwareBash
    assert issubclass(EqualsAwareBash, BashComplete)


@pytest.mark.parametrize("words, cword, args, incomplete, before", [
    (["robodyn", "gravity", "ir6", "--q", "elbow", "=", "0.5,sh"], 6,
     ["gravity", "ir6", "--q"], "elbow=0.5,sh", "elbow="),
    (["robodyn", "wrench", "ir6", "--frame", "=", "to"], 5, ["wrench", "ir6"],
     "--frame=to", "--frame="),
    (["robodyn", "check", "quadruped", "--contact", "FL_foot", ":", "6"], 6,
     ["check", "quadruped", "--contact"], "FL_foot:6", "FL_foot:"),
    (["robodyn", "gravity", "ir6", "--q", "a", "=", "1,b", "=", "2"], 8,
     ["gravity", "ir6", "--q"], "a=1,b=2", "a=1,b="),
    (["robodyn", "gravity", "ir"], 2, ["gravity"], "ir", ""),
])
def test_split_words_are_glued_back(monkeypatch, words, cword, args, incomplete, before):
    """Words around "=" and ":" are one word again; click gets the words before it and
    the whole word; what bash keeps (up to its last break) is remembered."""
    complete, got = _complete(monkeypatch, words, cword)
    assert got == (args, incomplete)
    assert complete._before == before


def test_a_new_word_after_the_last_one_completes_from_nothing(monkeypatch):
    """COMP_CWORD past the words (the user typed a space): every word is an argument and
    the word completed is empty, with nothing kept."""
    complete, got = _complete(monkeypatch, ["robodyn", "gravity", "ir6", "--q", "a", "=",
                                            "1", ""], 7)  # the "" is lost in the joined COMP_WORDS
    assert got == (["gravity", "ir6", "--q", "a=1"], "")
    assert complete._before == ""


def test_a_word_inside_the_line_ignores_the_words_after_it(monkeypatch):
    """Completing the robot while options follow it: only the words before it are
    arguments."""
    _, got = _complete(monkeypatch, ["robodyn", "wrench", "ir", "--frame", "=", "tool0"], 2)
    assert got == (["wrench"], "ir")


@pytest.mark.parametrize("words, cword, item, expected", [
    (["robodyn", "gravity", "ir6", "--q", "elbow", "=", "0.5,sh"], 6,
     CompletionItem("elbow=0.5,shoulder_pan="), "plain,0.5,shoulder_pan="),
    (["robodyn", "wrench", "ir6", "--frame", "=", "to"], 5, CompletionItem("tool0"),
     "plain,tool0"),
    (["robodyn", "gravity", "s"], 2, CompletionItem("scara"), "plain,scara"),
    (["robodyn", "gravity", "s"], 2, CompletionItem("s", type="file"), "file,s"),
    (["robodyn", "gravity", "--rotors", "=", "ro"], 4, CompletionItem("ro", type="file"),
     "file,--rotors=ro"),
    (["robodyn", "gravity", "ir6", "--q", "a", "=", ""], 6, CompletionItem("other"),
     "plain,other"),
])
def test_answers_are_the_part_bash_replaces(monkeypatch, words, cword, item, expected):
    """A plain answer loses what bash keeps (the text up to the last break); a value
    completed for --option=value gets its option back first; file answers stay whole
    (bash's own file completion reads them), as do answers not extending the word."""
    complete, _ = _complete(monkeypatch, words, cword)
    assert complete.format_completion(item) == expected


def test_kept_text_and_answer_make_the_whole_completion(monkeypatch):
    """Whatever the word, the text bash keeps followed by the answer is the completion
    click gave."""
    words = ["robodyn", "gravity", "ir6", "--q", "a", "=", "1,b", "=", "2"]
    complete, _ = _complete(monkeypatch, words, 8)
    full = "a=1,b=2.5"
    kind, answer = complete.format_completion(CompletionItem(full)).split(",", 1)
    assert kind == "plain" and complete._before + answer == full


@pytest.mark.parametrize("words, cword, before", [
    (["robodyn", "wrench", "ir6", "--frame", "="], 4, "--frame="),
    (["robodyn", "check", "quadruped", "--contact", "FL_foot", ":"], 5, "FL_foot:"),
    (["robodyn", "gravity", "ir6", "--q", "a", "=", "1,b", "="], 7, "a=1,b="),
])
def test_on_a_break_bash_replaces_nothing_of_the_word(monkeypatch, words, cword, before):
    """With the cursor right after "=" or ":" bash's current word is that character, but
    the text it replaces is the empty one after it (a pty-driven bash 5 completes
    `--frame=` into `--frame==` when answered "=…"): all of the word is kept."""
    complete, got = _complete(monkeypatch, words, cword)
    assert got[1] == before and complete._before == before


@pytest.mark.parametrize("words, cword, item, expected", [
    (["robodyn", "wrench", "ir6", "--frame", "="], 4, CompletionItem("tool0"), "plain,tool0"),
    (["robodyn", "check", "quadruped", "--contact", "FL_foot", ":"], 5,
     CompletionItem("FL_foot:point"), "plain,point"),
])
def test_answers_after_a_break_do_not_repeat_it(monkeypatch, words, cword, item, expected):
    """`--frame=` and `FL_foot:` are answered with the value alone, which bash puts after
    the "=" or ":" already typed."""
    complete, _ = _complete(monkeypatch, words, cword)
    assert complete.format_completion(item) == expected
