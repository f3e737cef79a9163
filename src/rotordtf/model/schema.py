"""The model schema: pydantic v2 classes, every quantity an SI float.

Field units: lengths and positions m, areas m^2, second moments of area
m^4, moduli Pa, densities kg/m^3, masses kg, mass moments of inertia
kg m^2, stiffnesses N/m, damping coefficients N s/m, speeds rad/s. In a
model file each quantity may instead be a string with a unit ("1.2 in").
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (AfterValidator, BaseModel, ConfigDict, Field, PrivateAttr,
                      ValidationInfo, field_validator, model_validator)
from pydantic_core import PydanticCustomError

from .checks import check_model_data
from .errors import format_path
from .units import (Damping, Length, NonNegativeAngularSpeed, NonNegativeDensity,
                    NonNegativeLength, NonNegativeMass, NonNegativeMassInertia,
                    PositiveArea, PositiveLength, PositiveModulus, PositiveSecondMoment,
                    Stiffness, quantity)

__all__ = ["Material", "Node", "Segment", "Rotor", "Disk", "Bearing", "InterShaftBearing",
           "Support", "Operating", "Model"]


def _fail(kind: str, message: str) -> PydanticCustomError:
    """A pydantic error of type `kind` whose text is exactly `message`."""
    return PydanticCustomError(kind, "{detail}", {"detail": message})


def _check_ident(value: str) -> str:
    if not value or any(c.isspace() or c in ",:" for c in value):
        raise _fail("identifier", "expected an id without spaces, ',' or ':' (ids are used in "
                    f"'--at z7,inner:0.3' lists); found {value!r}")
    return value


Ident = Annotated[str, AfterValidator(_check_ident)]
"""An id or name: non-empty, no whitespace, ',' or ':'."""

NonZeroRatio = quantity("", "speed ratio to the reference speed (negative: counter-rotating)",
                        nonzero=True)


class _Base(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=False, populate_by_name=True,
                              coerce_numbers_to_str=True)


class Material(_Base):
    """Isotropic material."""

    E: PositiveModulus = Field(description="Young's modulus, Pa (> 0)")
    rho: NonNegativeDensity = Field(description="density, kg/m^3 (>= 0)")
    G: PositiveModulus | None = Field(None, description="shear modulus, Pa (> 0); unused by Rayleigh beams")


class Node(_Base):
    """A station on a rotor."""

    id: Ident = Field(description="node id, unique across the whole model")
    z: Length = Field(description="axial position, m")


class Segment(_Base):
    """A uniform shaft span between two nodes of the same rotor.

    Section: either `d_outer` (and optionally `d_inner`, a tube) or both
    `A` and `I`. `area` (m^2) and `inertia` (m^4, diametral second moment
    of area) give the section in either case.
    """

    id: Ident = Field(description="segment id, unique across the model")
    start: str = Field(alias="from", description="node id at the lower z end")
    end: str = Field(alias="to", description="node id at the higher z end")
    material: str = Field(description="key into the model's materials")
    d_outer: PositiveLength | None = Field(None, description="outer diameter, m (> 0)")
    d_inner: NonNegativeLength = Field(0.0, description="inner (bore) diameter, m (>= 0, < d_outer)")
    A: PositiveArea | None = Field(None, description="cross-section area, m^2 (> 0)")
    I: PositiveSecondMoment | None = Field(None, description="diametral second moment of area, m^4 (> 0)")
    beam: Literal["rayleigh", "euler-bernoulli"] = Field("rayleigh", description="beam theory")

    @field_validator("d_inner")
    @classmethod
    def _bore_inside(cls, value: float, info: ValidationInfo) -> float:
        outer = info.data.get("d_outer")
        if outer is not None and value >= outer:
            raise _fail("bore", f"expected d_inner < d_outer = {outer:g} m; found {value:g} m")
        return value

    @model_validator(mode="after")
    def _one_section(self) -> "Segment":
        by_d, by_ai = self.d_outer is not None, (self.A is not None, self.I is not None)
        if by_d and any(by_ai):
            msg = "section given twice; expected either d_outer (and d_inner) or A and I, not both"
        elif not by_d and not any(by_ai):
            msg = "no section given; expected d_outer (and optionally d_inner), or both A and I"
        elif not by_d and not all(by_ai):
            msg = f"{'A' if by_ai[0] else 'I'} given alone; expected both A and I (or d_outer)"
        elif not by_d and self.d_inner != 0:
            msg = "d_inner given without d_outer; expected d_outer with it (or A and I alone)"
        else:
            return self
        raise _fail("section", msg)

    @property
    def area(self) -> float:
        """Cross-section area, m^2."""
        if self.A is not None:
            return self.A
        return math.pi / 4 * (self.d_outer**2 - self.d_inner**2)

    @property
    def inertia(self) -> float:
        """Diametral second moment of area, m^4."""
        if self.I is not None:
            return self.I
        return math.pi / 64 * (self.d_outer**4 - self.d_inner**4)


class Rotor(_Base):
    """One shaft turning at `ratio` times the reference speed."""

    name: Ident = Field(description="rotor name, unique; used in 'ROTOR:Z' locations")
    ratio: NonZeroRatio = Field(1.0, description="speed / reference speed; negative: counter-rotating")
    free: bool = Field(False, description="allow a rotor with no support (free-free)")
    nodes: list[Node] = Field(min_length=2, description="stations of the rotor")
    segments: list[Segment] = Field(min_length=1, description="shaft spans joining the nodes")


class Disk(_Base):
    """Rigid thin disk at a node, turning with its rotor."""

    id: Ident = Field(description="disk id, unique among disks")
    node: str = Field(description="node id")
    m: NonNegativeMass = Field(description="mass, kg (>= 0)")
    Id: NonNegativeMassInertia = Field(description="diametral mass moment of inertia, kg m^2 (>= 0)")
    Ip: NonNegativeMassInertia = Field(description="polar mass moment of inertia, kg m^2 (>= 0)")


class Bearing(_Base):
    """Linear bearing (or seal) from a node to ground; force on the shaft
    = -[[kxx, kxy], [kyx, kyy]] [u, v] - [[cxx, cxy], [cyx, cyy]] [u', v']."""

    id: Ident = Field(description="bearing id, unique among bearings and intershaft bearings")
    node: str = Field(description="node id")
    kxx: Stiffness = Field(0.0, description="direct stiffness, N/m")
    kxy: Stiffness = Field(0.0, description="cross-coupled stiffness, N/m")
    kyx: Stiffness = Field(0.0, description="cross-coupled stiffness, N/m")
    kyy: Stiffness = Field(0.0, description="direct stiffness, N/m")
    cxx: Damping = Field(0.0, description="direct damping, N s/m")
    cxy: Damping = Field(0.0, description="cross-coupled damping, N s/m")
    cyx: Damping = Field(0.0, description="cross-coupled damping, N s/m")
    cyy: Damping = Field(0.0, description="direct damping, N s/m")


class InterShaftBearing(_Base):
    """Linear bearing between two rotors; the force on the inner node is
    -Kb (a_inner - a_outer), the opposite on the outer node."""

    id: Ident = Field(description="bearing id, unique among bearings and intershaft bearings")
    inner: str = Field(description="node id on the inner rotor")
    outer: str = Field(description="node id on the outer rotor (another rotor)")
    kxx: Stiffness = Field(0.0, description="direct stiffness, N/m")
    kxy: Stiffness = Field(0.0, description="cross-coupled stiffness, N/m")
    kyx: Stiffness = Field(0.0, description="cross-coupled stiffness, N/m")
    kyy: Stiffness = Field(0.0, description="direct stiffness, N/m")
    cxx: Damping = Field(0.0, description="direct damping, N s/m")
    cxy: Damping = Field(0.0, description="cross-coupled damping, N s/m")
    cyx: Damping = Field(0.0, description="cross-coupled damping, N s/m")
    cyy: Damping = Field(0.0, description="direct damping, N s/m")


class Support(_Base):
    """Simple support: u = v = 0 at the node (a constraint, not a spring)."""

    node: str = Field(description="node id")
    type: Literal["pinned"] = "pinned"


class Operating(_Base):
    """Operating speed range of the reference speed (API 684 margins)."""

    min: NonNegativeAngularSpeed = Field(description="minimum operating speed, rad/s")
    max: NonNegativeAngularSpeed = Field(description="maximum continuous speed, rad/s")


class Model(_Base):
    """A complete machine. `source`, `sha256` and `warnings` are set by
    `load_model`; they are not fields (not dumped, not compared)."""

    name: str
    description: str = ""
    materials: dict[str, Material]
    rotors: list[Rotor] = Field(min_length=1)
    disks: list[Disk] = []
    bearings: list[Bearing] = []
    intershaft_bearings: list[InterShaftBearing] = []
    supports: list[Support] = []
    operating: Operating | None = None

    _source: str | None = PrivateAttr(None)
    _sha256: str | None = PrivateAttr(None)
    _warnings: list[str] = PrivateAttr(default_factory=list)

    @model_validator(mode="after")
    def _cross_checks(self, info: ValidationInfo) -> "Model":
        if (info.context or {}).get("rotordtf_skip_checks"):
            return self
        errors, warnings = check_model_data(self.model_dump(by_alias=True))
        self._warnings = [f"{format_path(w.path)}: {w.message}" for w in warnings]
        if errors:
            raise _fail("model_check", "; ".join(f"{format_path(e.path)}: {e.message}" for e in errors))
        return self

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Model):
            return NotImplemented
        return type(self) is type(other) and self.model_dump() == other.model_dump()

    __hash__ = None  # mutable

    @property
    def source(self) -> str | None:
        """The model file path as given to `load_model`."""
        return self._source

    @source.setter
    def source(self, value: str | None) -> None:
        self._source = value

    @property
    def sha256(self) -> str | None:
        """sha256 hex digest of the model file's bytes."""
        return self._sha256

    @sha256.setter
    def sha256(self, value: str | None) -> None:
        self._sha256 = value

    @property
    def warnings(self) -> list[str]:
        """Non-fatal findings (e.g. an intershaft bearing joining different z)."""
        return self._warnings

    @warnings.setter
    def warnings(self, value: list[str]) -> None:
        self._warnings = list(value)

    def node_rotor(self, node_id: str) -> int:
        """Index in `rotors` of the rotor owning node `node_id` (KeyError if none)."""
        for index, rotor in enumerate(self.rotors):
            if any(node.id == node_id for node in rotor.nodes):
                return index
        raise KeyError(f"unknown node {node_id!r}")

    def find_node(self, node_id: str) -> Node:
        """The node with id `node_id` (KeyError if none)."""
        for rotor in self.rotors:
            for node in rotor.nodes:
                if node.id == node_id:
                    return node
        raise KeyError(f"unknown node {node_id!r}")
