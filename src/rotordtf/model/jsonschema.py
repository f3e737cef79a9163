"""The JSON Schema of the model file format (for editors: completion, checks).

`json_schema()` is what `rotordtf schema` prints and what
docs/model.schema.json holds. Quantities are numbers (SI) or strings with a
unit; each carries its SI unit as `x-unit`. The schema checks the shape of
a file; the cross-checks (references, geometry) need `rotordtf validate`.
"""

from __future__ import annotations

from typing import Any

from .include import LISTS, MAPPINGS
from .schema import Model

__all__ = ["json_schema"]

_INCLUDE = {
    "description": "file(s) with shared sections (materials, a bearing library, ...), "
                   "relative to this file",
    "anyOf": [{"type": "string"}, {"type": "array", "items": {"type": "string"}}],
}


def json_schema() -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of a rotordtf model file."""
    schema = Model.model_json_schema(by_alias=True, mode="validation")
    schema["properties"]["include"] = _INCLUDE
    out = {"$schema": "https://json-schema.org/draft/2020-12/schema",
           "$id": "https://rotordtf.example/model.schema.json",
           "title": "rotordtf model file"}
    out.update({k: v for k, v in schema.items() if k != "title"})
    return out


def shared_sections() -> tuple[str, ...]:
    """Sections an included file may hold."""
    return MAPPINGS + LISTS
