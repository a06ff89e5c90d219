"""Bash completion that keeps robodyn's `name=value` and `frame:kind` words whole.

Imported (and registered with click) only when a shell asks for completions.
"""

from __future__ import annotations

import os

from click.shell_completion import (
    BashComplete,
    CompletionItem,
    add_completion_class,
    split_arg_string,
)

_BREAKS = ("=", ":")  # of bash's COMP_WORDBREAKS, the ones robodyn's values contain


class EqualsAwareBash(BashComplete):
    """Bash completion that reads `elbow=0.5,sh` and `foot:po` as one word each, as the
    other shells do.

    Bash breaks words at "=" and ":" (COMP_WORDBREAKS), so it hands click `elbow`, `=`,
    `0.5,sh`; this glues them back for click and answers with the part after the last
    break, which is the word bash replaces (nothing, when the word is the break itself:
    `--frame=` is completed after its "=").
    """

    def get_completion_args(self) -> tuple[list[str], str]:
        words = split_arg_string(os.environ["COMP_WORDS"])
        cword = int(os.environ["COMP_CWORD"])
        merged: list[str] = []
        position, typed = len(words), 0
        for index, word in enumerate(words):
            if merged and (word in _BREAKS or words[index - 1] in _BREAKS):
                typed = len(merged[-1])
                merged[-1] += word
            else:
                typed = 0
                merged.append(word)
            if index == cword:  # what bash does not replace: on a break, none of it
                position = len(merged) - 1
                self._before = merged[-1] if word in _BREAKS else merged[-1][:typed]
        if cword >= len(words):
            position, self._before = len(merged), ""
        self._word = merged[position] if position < len(merged) else ""
        return merged[1:position], self._word

    def format_completion(self, item: CompletionItem) -> str:
        value = str(item.value)
        option, equals, _ = self._word.partition("=")
        if option.startswith("-") and equals and not value.startswith(option):
            value = f"{option}={value}"  # click completed the value of --option=value
        if item.type == "plain" and value.startswith(self._before):
            value = value[len(self._before):]
        return f"{item.type},{value}"


add_completion_class(EqualsAwareBash, "bash")
