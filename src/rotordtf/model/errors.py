"""ModelError and the (path, message) issues it is built from."""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

__all__ = ["ModelError", "Issue", "format_path"]

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class ModelError(Exception):
    """Bad model input. `errors`: one human message per problem, each
    ``FILE:LINE:COLUMN: PATH: what was found, what was expected``
    (line and column when known). `str(err)` joins them, one per line."""

    def __init__(self, errors: list[str]):
        self.errors = list(errors)
        super().__init__("\n".join(self.errors))

    def __str__(self) -> str:
        return "\n".join(self.errors)


@dataclass
class Issue:
    """A problem found at `path` (a tuple of keys and indices).

    `related`: another path the message refers to (e.g. where a duplicate
    id was first defined); its line is appended when known.
    """

    path: tuple
    message: str
    related: tuple | None = None
    key: bool = False  # locate at the mapping key rather than the value
    loc: tuple[int, int] | None = None  # explicit (line, column), else from the path
    source: str | None = None  # explicit file (with loc, the path is in that file), else the model file


def format_path(path: tuple[Any, ...]) -> str:
    """``("rotors", 0, "segments", 1, "to")`` -> ``rotors[0].segments[1].to``."""
    out = ""
    for part in path:
        if isinstance(part, int) and not isinstance(part, bool):
            out += f"[{part}]"
        elif part == "[key]":
            out += " (key)"
        elif isinstance(part, str) and _IDENT.match(part):
            out += f".{part}" if out else part
        else:
            out += f"[{str(part)!r}]"
    return out or "(top level)"
