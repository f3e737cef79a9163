"""Speed-dependent bearing coefficients: the ``table:`` of a bearing.

A table gives any of the eight coefficients at a list of speeds::

    bearings:
      - id: B1
        node: n0
        table:
          interpolation: pchip        # or linear (default pchip)
          speed: [0, 500, 1000, "15000 rpm"]
          kxx: [1.0e7, 1.1e7, 1.3e7, 1.6e7]
          kxy: [0, 2.0e5, 4.0e5, 8.0e5]
          cxx: [2000, 2000, 1900, 1800]

Coefficients absent from the table take the bearing's constant value (0 by
default); a coefficient may not be given both ways.  The table's speed is the
speed of the rotor the bearing supports, ``|ratio| × Ω``; for an inter-shaft
bearing, the relative speed of its two rotors ``|(r_inner − r_outer) Ω|``.
Speeds are strictly increasing and ≥ 0.  Outside the table the end values
are held, and every analysis warns and marks the points (never a silent
extrapolation).  See ``rotordtf.dtf.lumped.SpeedTable`` for the evaluation.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from .units import AngularSpeed, Damping, Stiffness

COEFFICIENTS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


def _fail(message: str) -> PydanticCustomError:
    return PydanticCustomError("bearing_table", "{detail}", {"detail": message})


class BearingTable(BaseModel):
    """Bearing coefficients vs speed (rad/s), interpolated (PCHIP or linear)."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, coerce_numbers_to_str=True)

    speed: list[AngularSpeed] = Field(min_length=2, description="speeds, rad/s, strictly increasing, >= 0")
    interpolation: Literal["pchip", "linear"] = Field("pchip", description="pchip (shape-preserving cubic) or linear")
    kxx: list[Stiffness] | None = Field(None, description="N/m at each speed")
    kxy: list[Stiffness] | None = Field(None, description="N/m at each speed")
    kyx: list[Stiffness] | None = Field(None, description="N/m at each speed")
    kyy: list[Stiffness] | None = Field(None, description="N/m at each speed")
    cxx: list[Damping] | None = Field(None, description="N s/m at each speed")
    cxy: list[Damping] | None = Field(None, description="N s/m at each speed")
    cyx: list[Damping] | None = Field(None, description="N s/m at each speed")
    cyy: list[Damping] | None = Field(None, description="N s/m at each speed")

    @model_validator(mode="after")
    def _consistent(self) -> "BearingTable":
        sp = self.speed
        if sp[0] < 0:
            raise _fail(f"expected speeds >= 0 (the table is vs the speed magnitude); found {sp[0]:g} rad/s")
        for a, b in zip(sp, sp[1:]):
            if not b > a:
                raise _fail(f"expected strictly increasing speeds; found {a:g} then {b:g} rad/s")
        given = self.columns()
        if not given:
            raise _fail("expected at least one coefficient column (kxx ... cyy) in the table")
        for name, values in given.items():
            if len(values) != len(sp):
                raise _fail(f"column {name} has {len(values)} values; expected {len(sp)}, one per speed")
        return self

    def columns(self) -> dict[str, list[float]]:
        """The coefficient columns given, by name."""
        return {n: getattr(self, n) for n in COEFFICIENTS if getattr(self, n) is not None}


def check_table_vs_constants(bearing):
    """A coefficient given both as a constant and in the table is an error."""
    table = getattr(bearing, "table", None)
    if table is None:
        return bearing
    both = sorted(set(table.columns()) & (bearing.model_fields_set - {"table"}))
    if both:
        raise _fail(f"{', '.join(both)} given both as a constant and in the table; expected one of them")
    return bearing
