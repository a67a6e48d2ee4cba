"""Small changes to a study file's text, so one shipped file serves several runs (the benchmark's
sizes, a test's variants) and its text exists once:

    text = set_values(path.read_text(), {"study.chunk": 50, "sample.size": 21})
    study = parse_study(text, source=...)

Only keys of single tables ([study], [sample], [pareto], [payload]) with a number, a string or a
boolean: the line `key = ...` of that table is rewritten (added under the header when missing).
The result is checked by reading it back: every change must be there."""
from __future__ import annotations

import json
import re
import tomllib

from .errors import StudyError

__all__ = ["set_values"]


def _literal(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: JSON's escapes are TOML's
    raise StudyError(f"set_values: {value!r} is no number, string or boolean")


def set_values(text: str, changes: dict) -> str:
    """`text` with each "table.key" of `changes` set to its value (StudyError naming a change that
    cannot be made: no such table, an array of tables, a value of another kind)."""
    lines = text.split("\n")
    for dotted, value in changes.items():
        table, _, key = dotted.partition(".")
        if not key or not re.fullmatch(r"[A-Za-z0-9_]+", key):
            raise StudyError(f"set_values: {dotted!r} is not 'table.key'")
        heads = [i for i, s in enumerate(lines) if s.strip().startswith("[")]
        head = [i for i in heads if lines[i].split("#")[0].strip() == f"[{table}]"]
        if len(head) != 1:
            raise StudyError(f"set_values: the text has no single [{table}] table for {dotted!r}")
        start = head[0]
        end = min([i for i in heads if i > start], default=len(lines))
        pattern = re.compile(rf"^\s*{key}\s*=")
        at = [i for i in range(start + 1, end) if pattern.match(lines[i])]
        line = f"{key} = {_literal(value)}"
        if at:
            lines[at[0]] = line
        else:
            lines.insert(start + 1, line)
    out = "\n".join(lines)
    doc = tomllib.loads(out)
    for dotted, value in changes.items():
        table, _, key = dotted.partition(".")
        if doc.get(table, {}).get(key) != value:
            raise StudyError(f"set_values: {dotted} = {value!r} did not take (a multi-line value?)")
    return out
