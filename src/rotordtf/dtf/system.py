"""The global dynamic system ``M(s, Ω)``: exact, pole-free, banded (method.md §6).

Unknowns are the displacements ``a = [u, θx, v, θy]`` of every node and, for
every *span* (a uniform piece of a shaft segment), the internal force
``σ = [Fx, Mx, Fy, My]`` at its start.  The equations are, per span from node
``i`` to node ``j`` with transfer matrix ``T``,

    Taa a_i + Tas σ - a_j = 0                       (compatibility)

and, at every node, force balance

    Σ_starting spans σ - Σ_ending spans (Tsa a_i + Tss σ) + Z_lumped a = Q.

Eliminating ``σ`` gives the classic dynamic stiffness ``K(s)`` (with poles at
the spans' clamped–clamped frequencies); keeping it gives a matrix whose
entries are entire in ``s``, so ``det M`` has no poles and its zeros are
exactly the eigenvalues (``det M = ±det K · Π det Tas``).  Segments are cut
into spans short against the shortest wavelength in the analysis
(``growth × length ≤ KAPPA``), which keeps every ``T`` well conditioned:
this is how accuracy is kept at high frequency.  Spans are exact, so the
cut changes nothing but conditioning.

Unknowns are ordered along the axis, so ``M`` is banded and factored by
banded LU.  Internally unknowns and equations are scaled by a reference
length and bending stiffness so that entries are of order one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse

from . import banded
from .expm import expm
from .lumped import LumpedPart, bearing, intershaft, thin_disk
from .segment import KAPPA, Section, pieces_needed, scaled_exponent, state_scale

#: number of unknowns per node (u, θx, v, θy)
NDOF = 4


@dataclass(frozen=True)
class Span:
    """A uniform span of a segment: from block ``start`` to block ``end``."""

    segment: str
    rotor: int
    z0: float
    length: float
    sec: Section
    ratio: float
    start: int  #: block index of the start node
    end: int  #: block index of the end node
    block: int  #: block index of the span's σ unknowns


@dataclass(frozen=True)
class NodeBlock:
    """A node of the assembly; ``hidden`` ones are span junctions inside a segment."""

    id: str
    rotor: int
    z: float
    hidden: bool


def segment_section(model, seg) -> Section:
    """Section of a model segment (SI)."""
    mat = model.materials[seg.material]
    rho_i = 0.0 if seg.beam == "euler-bernoulli" else mat.rho * seg.inertia
    return Section(mat.E * seg.inertia, mat.rho * seg.area, rho_i)


def lumped_parts(model, damped: bool = True) -> list[LumpedPart]:
    """Disks, bearings and inter-shaft bearings of the model as lumped parts."""
    parts = []
    for d in model.disks:
        ratio = model.rotors[model.node_rotor(d.node)].ratio
        parts.append(thin_disk(d.id, d.node, d.m, d.Id, d.Ip, ratio))
    for b in model.bearings:
        parts.append(bearing(b.id, b.node, coefficients(b, damped)))
    for b in model.intershaft_bearings:
        parts.append(intershaft(b.id, b.inner, b.outer, coefficients(b, damped)))
    return parts


def coefficients(b, damped: bool) -> dict:
    names = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")
    coef = {n: float(getattr(b, n)) for n in names}
    if not damped:
        coef.update(cxx=0.0, cxy=0.0, cyx=0.0, cyy=0.0)
    return coef


def span_counts(model, max_s: float, max_speed: float) -> dict[str, int]:
    """Number of spans per segment so that growth × span length ≤ KAPPA."""
    ring = max_s * np.exp(1j * np.linspace(0, np.pi, 9))
    counts = {}
    for rotor in model.rotors:
        spin = abs(rotor.ratio) * max_speed
        z = {n.id: n.z for n in rotor.nodes}
        for seg in rotor.segments:
            counts[seg.id] = pieces_needed(ring, spin, segment_section(model, seg), z[seg.end] - z[seg.start])
    return counts


class System:
    """The assembled ``M(s, Ω)`` of a model, valid for ``|s| ≤ max_s``, ``|Ω| ≤ max_speed``.

    Beyond those bounds results stay exact in theory but lose conditioning;
    build a new System for a larger region.  ``damped=False`` drops the
    bearing damping (undamped critical speeds).
    """

    def __init__(self, model, max_s: float, max_speed: float = 0.0, damped: bool = True):
        self.model = model
        self.damped = damped
        self.max_s, self.max_speed = float(max_s), float(max_speed)
        self._build_blocks(span_counts(model, self.max_s, self.max_speed))
        self.parts = lumped_parts(model, damped)
        self._build_scaling()
        self._build_pattern()

    # ---------------------------------------------------------------- layout
    def _build_blocks(self, counts: dict[str, int]) -> None:
        nodes: list[NodeBlock] = []
        keys: list[tuple] = []
        spans_raw = []
        index: dict[str, int] = {}
        for r, rotor in enumerate(self.model.rotors):
            for n in rotor.nodes:
                index[n.id] = len(nodes)
                nodes.append(NodeBlock(n.id, r, n.z, False))
            z = {n.id: n.z for n in rotor.nodes}
            for seg in rotor.segments:
                sec = segment_section(self.model, seg)
                k = counts[seg.id]
                z0, z1 = z[seg.start], z[seg.end]
                length = (z1 - z0) / k
                chain = [index[seg.start]]
                for p in range(1, k):
                    chain.append(len(nodes))
                    index[f"{seg.id}#{p}"] = len(nodes)
                    nodes.append(NodeBlock(f"{seg.id}#{p}", r, z0 + p * length, True))
                chain.append(index[seg.end])
                for p in range(k):
                    spans_raw.append((seg.id, r, z0 + p * length, length, sec, rotor.ratio,
                                      chain[p], chain[p + 1]))
        n_nodes = len(nodes)
        keys = [(nb.z, 0, nb.rotor, i) for i, nb in enumerate(nodes)]
        keys += [(sp[2] + sp[3] / 2, 1, sp[1], n_nodes + i) for i, sp in enumerate(spans_raw)]
        order = sorted(range(len(keys)), key=lambda i: keys[i])
        position = np.empty(len(keys), int)
        position[order] = np.arange(len(keys))
        self.nodes = nodes
        self.node_index = index
        self.block_pos = position  # block b (nodes first, then spans) -> position along the axis
        self.spans = [Span(*sp[:6], start=sp[6], end=sp[7], block=n_nodes + i)
                      for i, sp in enumerate(spans_raw)]

    def _dofs(self, block: int) -> np.ndarray:
        """Full (unreduced) unknown indices of a block."""
        return NDOF * self.block_pos[block] + np.arange(NDOF)

    def _build_scaling(self) -> None:
        lengths = np.array([sp.length for sp in self.spans])
        eis = np.array([sp.sec.ei for sp in self.spans])
        self.ref_length = float(np.median(lengths))
        self.ref_ei = float(np.median(eis))
        ell, ei = self.ref_length, self.ref_ei
        self.disp_scale = np.array([1 / ell, 1.0, 1 / ell, 1.0])
        self.force_scale = np.array([ell**2 / ei, ell / ei, ell**2 / ei, ell / ei])
        nfull = NDOF * len(self.block_pos)
        self.unknown_scale = np.empty(nfull)  # x̂ = scale · x
        self.equation_scale = np.empty(nfull)  # node rows balance forces, span rows displacements
        for b in range(len(self.block_pos)):
            is_node = b < len(self.nodes)
            self.unknown_scale[self._dofs(b)] = self.disp_scale if is_node else self.force_scale
            self.equation_scale[self._dofs(b)] = self.force_scale if is_node else self.disp_scale

    def _build_pattern(self) -> None:
        """Static sparsity: index arrays of every contribution, reduced by the supports."""
        nfull = NDOF * len(self.block_pos)
        keep = np.ones(nfull, bool)
        for sup in self.model.supports:
            d = self._dofs(self.node_index[sup.node])
            keep[d[[0, 2]]] = False  # u = v = 0: drop the unknowns and their balance rows
        self.keep = keep
        self.reduced = np.full(nfull, -1)
        self.reduced[keep] = np.arange(int(keep.sum()))
        self.n = int(keep.sum())

        rows, cols = [], []
        const_rows, const_cols, const_vals = [], [], []

        def add(r, c):
            rr, cc = np.meshgrid(r, c, indexing="ij")
            rows.append(rr.ravel())
            cols.append(cc.ravel())

        def add_const(r, c, v):
            const_rows.append(r)
            const_cols.append(c)
            const_vals.append(np.full(len(r), v))

        for sp in self.spans:
            di, dj, ds = self._dofs(sp.start), self._dofs(sp.end), self._dofs(sp.block)
            add(ds, di)  # compat: Taa
            add(ds, ds)  # compat: Tas
            add(dj, di)  # balance j: -Tsa
            add(dj, ds)  # balance j: -Tss
            add_const(ds, dj, -1.0)  # compat: -a_j
            add_const(di, ds, 1.0)  # balance i: +σ
        self._n_span_entries = sum(len(r) for r in rows)
        for part in self.parts:
            d = np.concatenate([self._dofs(self.node_index[nd]) for nd in part.nodes])
            add(d, d)
        rows = np.concatenate(rows)
        cols = np.concatenate(cols)
        const_rows = np.concatenate(const_rows)
        const_cols = np.concatenate(const_cols)
        const_vals = np.concatenate(const_vals)

        r_all = self.reduced[np.concatenate([rows, const_rows])]
        c_all = self.reduced[np.concatenate([cols, const_cols])]
        ok = (r_all >= 0) & (c_all >= 0)
        diff = r_all[ok] - c_all[ok]
        self.kl = int(max(0, diff.max()))
        self.ku = int(max(0, -diff.min()))
        nb = 2 * self.kl + self.ku + 1
        self.band_rows = nb

        lin = np.where(ok, (self.kl + self.ku + r_all - c_all) * self.n + c_all, -1)
        n_var = len(rows)
        var_lin, const_lin = lin[:n_var], lin[n_var:]
        # sum duplicates of the s-dependent entries through a sparse aggregation matrix
        valid = var_lin >= 0
        uniq, inv = np.unique(var_lin[valid], return_inverse=True)
        self._agg = scipy.sparse.csr_matrix(
            (np.ones(len(inv)), (np.flatnonzero(valid), inv)), shape=(n_var, len(uniq)))
        self._agg_target = uniq
        const = np.zeros(nb * self.n, complex)
        np.add.at(const, const_lin[const_lin >= 0], const_vals[const_lin >= 0])
        self._const = const
        # physical→scaled factors for every s-dependent entry (row scale / column scale)
        self._entry_scale = self.equation_scale[rows] / self.unknown_scale[cols]

    # ------------------------------------------------------------ evaluation
    def span_transfers(self, s: np.ndarray, speed: np.ndarray) -> np.ndarray:
        """Physical transfer matrices of every span: (nspan, nz, 8, 8)."""
        out = np.empty((len(self.spans), len(s), 8, 8), complex)
        groups: dict[tuple, list[int]] = {}
        for i, sp in enumerate(self.spans):
            groups.setdefault((sp.sec, sp.length, sp.ratio), []).append(i)
        for (sec, length, ratio), idx in groups.items():
            sc = state_scale(sec, length)
            t = expm(scaled_exponent(s, speed * ratio, sec, length))
            out[idx] = (t * (1.0 / sc)[:, None] * sc[None, :])[None]
        return out

    def _values(self, s: np.ndarray, speed: np.ndarray) -> np.ndarray:
        """All s-dependent entries (physical units) in pattern order: (nz, nnz)."""
        t = self.span_transfers(s, speed)
        nz = len(s)
        blocks = [t[:, :, :4, :4], t[:, :, :4, 4:], -t[:, :, 4:, :4], -t[:, :, 4:, 4:]]
        span_vals = np.stack(blocks, axis=1)  # (nspan, 4, nz, 4, 4)
        span_vals = np.moveaxis(span_vals, 2, 0).reshape(nz, -1)
        parts = [p.value(s, speed, self.damped).reshape(nz, -1) for p in self.parts]
        return np.concatenate([span_vals] + parts, axis=1)

    def band(self, s, speed=0.0) -> np.ndarray:
        """Scaled ``M`` in LAPACK band storage for each (s, speed): (nz, rows, n)."""
        s = np.atleast_1d(np.asarray(s, complex))
        speed = np.broadcast_to(np.asarray(speed, complex), s.shape)
        vals = self._values(s, speed) * self._entry_scale
        agg = (self._agg.T @ vals.T).T
        ab = np.broadcast_to(self._const, (len(s), self._const.size)).copy()
        ab[:, self._agg_target] += agg
        return ab.reshape(len(s), self.band_rows, self.n)

    def dense(self, s, speed=0.0) -> np.ndarray:
        """Scaled ``M`` as dense matrices: (nz, n, n)."""
        return banded.band_to_dense(self.band(s, speed), self.kl, self.ku)

    def factor(self, s: complex, speed: float = 0.0) -> banded.BandLU:
        """Banded LU of ``M(s, speed)``."""
        return banded.factor(self.band(s, speed)[0], self.kl, self.ku)

    def logdet(self, s, speed=0.0, chunk: int = 64) -> np.ndarray:
        """``log det M`` (log-magnitude + j·phase) at each s; speed broadcasts."""
        s = np.atleast_1d(np.asarray(s, complex))
        speed = np.broadcast_to(np.asarray(speed, complex), s.shape)
        out = np.empty(len(s), complex)
        for a in range(0, len(s), chunk):
            ab = self.band(s[a:a + chunk], speed[a:a + chunk])
            for i in range(len(ab)):
                out[a + i] = banded.factor(ab[i], self.kl, self.ku).logdet()
        return out

    # ------------------------------------------------------- loads, results
    def load_vector(self, node: str, force) -> np.ndarray:
        """Scaled right-hand side for a physical nodal force [Fx, Mx, Fy, My] (N, N·m)."""
        full = np.zeros(NDOF * len(self.block_pos), complex)
        d = self._dofs(self.node_index[node])
        full[d] = np.asarray(force, complex) * self.force_scale
        return full[self.keep]

    def unscale(self, x: np.ndarray) -> np.ndarray:
        """Physical full-length unknown vector(s) from a reduced scaled solution (..., n)."""
        full = np.zeros(x.shape[:-1] + (len(self.keep),), complex)
        full[..., self.keep] = x
        return full / self.unknown_scale

    def node_displacement(self, x_full: np.ndarray, node: str) -> np.ndarray:
        """[u, θx, v, θy] of a node from a physical full vector (m, rad)."""
        return x_full[..., self._dofs(self.node_index[node])]

    def span_at(self, rotor: int, z: float) -> Span:
        """The span of ``rotor`` that contains the axial position ``z`` (m)."""
        best = None
        for sp in self.spans:
            if sp.rotor == rotor and sp.z0 - 1e-12 <= z <= sp.z0 + sp.length + 1e-12:
                best = sp
                if z < sp.z0 + sp.length:
                    break
        if best is None:
            raise ValueError(f"no shaft of rotor {rotor} at z = {z} m")
        return best

    def state_at(self, x_full: np.ndarray, s: complex, speed: float, rotor: int, z: float) -> np.ndarray:
        """Physical state [u, θx, v, θy, Fx, Mx, Fy, My] inside a shaft at ``z`` (exact)."""
        sp = self.span_at(rotor, z)
        x0 = np.concatenate([x_full[..., self._dofs(sp.start)], x_full[..., self._dofs(sp.block)]], -1)
        dz = z - sp.z0
        if dz <= 0:
            return x0
        sc = state_scale(sp.sec, dz)
        t = expm(scaled_exponent(np.array([s]), np.array([speed * sp.ratio]), sp.sec, dz))[0]
        t = t * (1.0 / sc)[:, None] * sc[None, :]
        return x0 @ t.T
