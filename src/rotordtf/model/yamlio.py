"""YAML reading that remembers where every value came from.

`read_yaml` returns the plain data (dicts, lists, scalars, as PyYAML's safe
loader builds them) and a `Marks` table mapping a path such as
``("rotors", 0, "segments", 1, "to")`` to its 1-based (line, column).
Duplicate keys in a mapping, which PyYAML silently overwrites, are reported.

Numbers such as ``2e11`` (YAML 1.1 needs ``2.0e11``) are read as floats.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import yaml

Path = tuple  # of str (mapping keys) and int (sequence indices)
Loc = tuple[int, int]  # 1-based line, column


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads 1e5, 2E-3 (no dot) as floats, and turns
    any failure of a constructor (e.g. ``!!int x``) into a located error."""

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep=deep)
        except yaml.YAMLError:
            raise
        except Exception as exc:
            raise yaml.constructor.ConstructorError(
                None, None, f"cannot read {node.value!r} as {node.tag.rsplit(':', 1)[-1]}: {exc}",
                node.start_mark) from None


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


@dataclass
class Marks:
    """Where each path of a YAML document is.

    `values[path]`: the value for a scalar, the key (or the sequence item)
    for a collection; `keys[path]`: the mapping key itself.
    """

    values: dict[Path, Loc] = field(default_factory=dict)
    keys: dict[Path, Loc] = field(default_factory=dict)

    def locate(self, path: Path, key: bool = False) -> Loc | None:
        """Location of `path`, else of its longest located prefix."""
        path = tuple(path)
        while True:
            for table in ((self.keys, self.values) if key else (self.values,)):
                found = _lookup(table, path)
                if found:
                    return found
            if not path:
                return None
            path = path[:-1]


def _lookup(table: dict[Path, Loc], path: Path) -> Loc | None:
    if path in table:
        return table[path]
    alt = tuple(str(p) if isinstance(p, (int, float)) and not isinstance(p, bool) else p for p in path)
    return table.get(alt)


def _loc(mark) -> Loc:
    return (mark.line + 1, mark.column + 1)


def _walk(node, path: Path, marks: Marks, problems: list, depth: int = 0) -> None:
    if depth > 100:  # recursive aliases
        return
    if isinstance(node, yaml.MappingNode):
        seen: dict[str, Loc] = {}
        merges = []
        for key_node, value_node in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                merges.append(value_node)
                continue
            key = str(key_node.value) if isinstance(key_node, yaml.ScalarNode) else "?"
            sub = path + (key,)
            if key in seen:
                problems.append((sub, _loc(key_node.start_mark),
                                 f"duplicate key '{key}' (first given at line {seen[key][0]})"))
                continue
            seen[key] = _loc(key_node.start_mark)
            marks.keys[sub] = seen[key]
            scalar = isinstance(value_node, yaml.ScalarNode)
            marks.values[sub] = _loc(value_node.start_mark) if scalar else seen[key]
            _walk(value_node, sub, marks, problems, depth + 1)
        for merged in merges:  # '<<: *anchor' — explicit keys win
            for m in (merged.value if isinstance(merged, yaml.SequenceNode) else [merged]):
                if isinstance(m, yaml.MappingNode):
                    for key_node, value_node in m.value:
                        sub = path + (str(key_node.value),)
                        if sub not in marks.values:
                            marks.values[sub] = marks.keys[sub] = _loc(key_node.start_mark)
                            _walk(value_node, sub, marks, problems, depth + 1)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            marks.values[path + (i,)] = _loc(item.start_mark)
            _walk(item, path + (i,), marks, problems, depth + 1)


def read_yaml(text: str) -> tuple[Any, Marks, list[tuple[Path, Loc, str]]]:
    """Parse one YAML document: (data, marks, problems).

    `problems` lists (path, loc, message) for duplicate keys. Raises
    yaml.YAMLError (with `problem_mark` when known) on malformed YAML.
    """
    loader = _Loader(text)
    marks, problems = Marks(), []
    try:
        node = loader.get_single_node()
        if node is None:
            return None, marks, problems
        marks.values[()] = _loc(node.start_mark)
        _walk(node, (), marks, problems)
        return loader.construct_document(node), marks, problems
    except yaml.YAMLError:
        raise
    except Exception as exc:  # e.g. RecursionError on absurd nesting
        raise yaml.YAMLError(f"cannot read the YAML document: {exc!r}") from None
    finally:
        loader.dispose()


def yaml_error_location(exc: yaml.YAMLError) -> tuple[Loc | None, str]:
    """(loc, message) of a PyYAML error: where the problem was found."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    text = getattr(exc, "problem", None) or str(exc)
    context, cmark = getattr(exc, "context", None), getattr(exc, "context_mark", None)
    if context:
        text += f" ({context}" + (f" started at line {cmark.line + 1})" if cmark else ")")
    return (_loc(mark) if mark else None), text
