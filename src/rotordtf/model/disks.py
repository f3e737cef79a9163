"""Rigid disks: thin (at one node) or thick (between two adjacent nodes).

Units: masses kg, mass moments of inertia kg m^2, diameters m.
"""

from __future__ import annotations

import math

from pydantic import Field, ValidationInfo, field_validator, model_validator

from .segments import Base, Ident, Ref, fail
from .units import NonNegativeLength, NonNegativeMass, NonNegativeMassInertia, PositiveLength

__all__ = ["Disk"]

_MASS = ("m", "Id", "Ip")
_GEOMETRY = ("material", "d_outer", "d_inner")


class Disk(Base):
    """Rigid disk turning with its rotor.

    Thin (no `to`): at `node`, with `m`, `Id`, `Ip`. Thick (`to` given): a
    rigid body between the faces `node` and `to`, two adjacent nodes of one
    rotor with no shaft segment between them; its mass data are `m`, `Id`
    (about the disk's own centre), `Ip`, or the geometry `material`,
    `d_outer`, `d_inner` of a cylinder as thick as the node distance.
    """

    id: Ident = Field(description="disk id, unique among disks")
    node: Ref = Field(description="node id (the face at the lower z of a thick disk)")
    to: Ref | None = Field(None, description="thick disk: node id of the face at the higher z")
    m: NonNegativeMass | None = Field(None, description="mass, kg (>= 0)")
    Id: NonNegativeMassInertia | None = Field(
        None, description="diametral mass moment of inertia about the disk's centre, kg m^2 (>= 0)")
    Ip: NonNegativeMassInertia | None = Field(None, description="polar mass moment of inertia, kg m^2 (>= 0)")
    material: Ref | None = Field(None, description="thick disk by geometry: key into materials")
    d_outer: PositiveLength | None = Field(None, description="thick disk by geometry: outer diameter, m (> 0)")
    d_inner: NonNegativeLength = Field(0.0, description="thick disk by geometry: bore diameter, m (>= 0, < d_outer)")

    @field_validator("d_inner")
    @classmethod
    def _bore(cls, value: float, info: ValidationInfo) -> float:
        outer = info.data.get("d_outer")
        if outer is not None and value >= outer:
            raise fail("bore", f"expected d_inner < d_outer = {outer:g} m; found {value:g} m")
        return value

    @model_validator(mode="after")
    def _mass_data(self) -> "Disk":
        mass = [n for n in _MASS if getattr(self, n) is not None]
        geometry = [n for n in _GEOMETRY if getattr(self, n) not in (None, 0.0)]
        if mass and geometry:
            raise fail("section", f"{geometry[0]} given with {mass[0]}; expected the mass data "
                       "either as m, Id, Ip or as geometry (material, d_outer, d_inner), not both",
                       geometry[0])
        if geometry:
            if self.to is None:
                raise fail("section", f"{geometry[0]} given for a thin disk; expected 'to' (the "
                           "second face, which sets the thickness) with a disk given by geometry",
                           geometry[0])
            for name in ("material", "d_outer"):
                if getattr(self, name) is None:
                    raise fail("section", f"missing: {name} is required for a disk given by geometry",
                               name)
            return self
        for name in _MASS:
            if getattr(self, name) is None:
                alt = " (or material and d_outer for a thick disk)" if self.to is not None else ""
                raise fail("section", f"missing: {name} is required{alt}", name)
        return self

    @property
    def is_thick(self) -> bool:
        """True for a thick disk (between `node` and `to`)."""
        return self.to is not None

    def thickness(self, model) -> float:
        """Axial thickness, m: z(to) - z(node) (0 for a thin disk)."""
        if self.to is None:
            return 0.0
        return model.find_node(self.to).z - model.find_node(self.node).z

    def centre(self, model) -> float:
        """Axial position of the centre of mass, m."""
        z0 = model.find_node(self.node).z
        return z0 + self.thickness(model) / 2

    def mass_properties(self, model) -> tuple[float, float, float]:
        """(m kg, Id kg m^2 about the disk's own centre, Ip kg m^2).

        Given values, or for geometry a cylinder of outer radius R, bore r,
        thickness h and density rho: m = rho pi (R^2 - r^2) h,
        Id = m (3 (R^2 + r^2) + h^2) / 12, Ip = m (R^2 + r^2) / 2."""
        if self.m is not None:
            return self.m, self.Id, self.Ip
        h = self.thickness(model)
        big, small = (self.d_outer / 2) ** 2, (self.d_inner / 2) ** 2
        m = model.materials[self.material].rho * math.pi * (big - small) * h
        return m, m * (3 * (big + small) + h * h) / 12, m * (big + small) / 2
