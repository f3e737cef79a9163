"""ROSS (FEM) reference solutions of the shaft-disk and dual-rotor models.

These tests check the ROSS models in ``ross_models.py`` themselves: that the
data mapping is exact, that ROSS's critical speeds converge (h^4, monotonically)
towards the exact shaft-disk values as the mesh is refined, and that the dual
rotor reproduces the published unbalance-response peaks.  The comparison with
rotordtf's own values uses :func:`ross_models.ross_converged_values`.

Run: ``python -m pytest tests/test_ross_reference.py -q`` (about 20 s, of which
~6 s is ``import ross`` and ~6 s numba compilation in ROSS's first run_modal).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

_here = str(Path(__file__).resolve().parent)
if _here not in sys.path:
    sys.path.insert(0, _here)

import ross_models as rm  # noqa: E402

pytestmark = pytest.mark.ross

MESHES = (1, 2, 4, 8, 16)


@pytest.fixture(scope="module", autouse=True)
def _single_threaded_blas():
    """Small dense problems: BLAS threads only oversubscribe a shared machine
    (2.5x slower here under load).  No-op without threadpoolctl."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        yield
        return
    with threadpool_limits(limits=1):
        yield


@pytest.fixture(scope="module")
def ross():
    """ross imported once per module; skip cleanly if it cannot be imported."""
    try:
        return rm.import_ross()
    except Exception as exc:  # ImportError, or e.g. plotly>=7 breaking ross 2.3
        pytest.skip(
            "ross-rotordynamics is not importable "
            f"({type(exc).__name__}: {exc}); install the 'test' extra "
            "(pip install ross-rotordynamics 'plotly<7')"
        )


@pytest.fixture(scope="module")
def shaft_disk_table(ross):
    """{n: [CriticalSpeed]} with exact pinned supports, n = 1..32."""
    return rm.shaft_disk_convergence((*MESHES, 32), supports="pinned")


# --------------------------------------------------------------------------
# data mapping
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "A, I, kind",
    [
        (3.142e-4, 7.854e-9, "solid-scaled"),  # shaft-disk: no tube fits
        (7.2975e-4, 4.2373e-8, "solid-scaled"),  # dual rotor, inner
        (8.9192e-4, 3.5101e-7, "tube"),  # dual rotor, outer: 2.4 in x 2.0 in
    ],
)
def test_section_mapping_is_exact(ross, A, I, kind):
    sec = rm.ross_section(A, I)
    assert sec.kind == kind
    mat = rm._material(sec, "check")
    el = ross.ShaftElement(L=0.1, idl=sec.idl, odl=sec.odl, material=mat,
                           shear_effects=False, rotary_inertia=True, gyroscopic=True)
    rho, E = rm.RHO, rm.E_MOD
    assert el.phi == 0  # no shear
    assert mat.rho * el.A_l == pytest.approx(rho * A, rel=1e-13)
    assert mat.rho * el.A == pytest.approx(rho * A, rel=1e-13)
    assert mat.E * el.Ie_l == pytest.approx(E * I, rel=1e-13)
    assert mat.rho * el.Ie_l == pytest.approx(rho * I, rel=1e-13)
    assert el.m == pytest.approx(rho * A * 0.1, rel=1e-13)
    if kind == "tube":  # the real section, physical material
        assert sec.odl == pytest.approx(2.4 * 0.0254, rel=1e-4)
        assert sec.idl == pytest.approx(2.0 * 0.0254, rel=1e-4)
        assert sec.rho == pytest.approx(rho, rel=1e-12)
        assert sec.E == pytest.approx(E, rel=1e-12)


def test_shaft_disk_rotor_layout(ross):
    n = 4
    r = rm.shaft_disk_rotor(n)
    assert isinstance(r, ross.Rotor)
    assert len(r.shaft_elements) == 2 * n
    assert r.nodes == list(range(2 * n + 1))
    assert r.nodes_pos[n] == pytest.approx(0.4 / 3)
    assert r.nodes_pos[-1] == pytest.approx(0.4)
    (disk,) = r.disk_elements
    assert (disk.n, disk.m, disk.Id, disk.Ip) == (n, 16.47, 9.427e-2, 0.1861)
    assert [b.n for b in r.bearing_elements] == [0, 2 * n]
    for b in r.bearing_elements:
        K = b.K(0)
        assert K[0, 0] == K[1, 1] == rm.PINNED_STIFFNESS and K[0, 1] == K[1, 0] == 0
    assert all(not e.shear_effects and e.rotary_inertia and e.gyroscopic
               for e in r.shaft_elements)
    # total mass: shaft + disk
    assert r.m == pytest.approx(rm.RHO * 3.142e-4 * 0.4 + 16.47, rel=1e-12)


# --------------------------------------------------------------------------
# shaft-disk: convergence to the exact critical speeds
# --------------------------------------------------------------------------


def _reference(table):
    """Richardson (h^4) extrapolation from n = 16 and 32, per critical speed."""
    return [c32.speed + (c32.speed - c16.speed) / 15.0
            for c16, c32 in zip(table[16], table[32])]


def test_shaft_disk_critical_speeds_and_whirl(shaft_disk_table):
    exact = rm.SHAFT_DISK_EXACT
    for n, cs in shaft_disk_table.items():
        assert [c.whirl for c in cs] == [w for _, w in exact], n
    # converged ROSS values agree with the exact ones to their 2 quoted decimals
    for ref, (w_exact, _) in zip(_reference(shaft_disk_table), exact):
        assert abs(ref - w_exact) <= 0.005


def test_shaft_disk_converges_monotonically(shaft_disk_table, record_property):
    ref = _reference(shaft_disk_table)
    rows = []
    for k, w_ref in enumerate(ref):
        err = [shaft_disk_table[n][k].speed - w_ref for n in MESHES]
        rows.append(err)
        # from above, strictly decreasing
        assert all(e > 0 for e in err), err
        assert all(a > b for a, b in zip(err, err[1:])), err
        # cubic Hermite elements: error ~ h^4 (observed 4.0 .. 4.4)
        orders = [math.log2(a / b) for a, b in zip(err[1:], err[2:])]
        assert all(3.7 < p < 4.8 for p in orders), orders
        assert abs(err[-1]) < 1e-7  # n = 16: below 1e-7 rad/s (4e-10 relative)
    table = "\n".join(
        f"n={n:2d} " + " ".join(f"{shaft_disk_table[n][k].speed:.9f} ({rows[k][i]:.2e})"
                                for k in range(len(ref)))
        for i, n in enumerate(MESHES)
    )
    record_property("shaft_disk_convergence", table)
    print("\nROSS shaft-disk critical speeds, pinned (error vs Richardson ref)\n" + table)


def test_stiff_bearings_shift_is_c_over_k(ross, shaft_disk_table):
    """ROSS's own model (stiff bearings) differs from pinned by ~ -c/k."""
    pinned = [c.speed for c in shaft_disk_table[16]]
    shifts = {}
    for k in (1e12, 1e14):
        cs = rm.shaft_disk_critical_speeds(16, supports="bearings", support_stiffness=k)
        assert [c.whirl for c in cs] == [c.whirl for c in shaft_disk_table[16]]
        shifts[k] = np.array([c.speed for c in cs]) - pinned
    assert np.all(shifts[1e12] < 0) and np.all(shifts[1e14] < 0)
    np.testing.assert_allclose(-shifts[1e12] * 1e12, [4.70e7, 1.53e8, 4.78e8], rtol=0.01)
    np.testing.assert_allclose(-shifts[1e14] * 1e14, [4.70e7, 1.53e8, 4.78e8], rtol=0.05)
    assert np.all(np.abs(shifts[rm.PINNED_STIFFNESS]) / pinned < 1e-8)


def test_very_stiff_bearings_converge_like_pinned(ross, shaft_disk_table):
    """At k = 1e17 the -c/k shift (<= 5e-9 rad/s) is below the n=16 FEM error:
    ROSS's own stiff-bearing model then also converges monotonically."""
    ref = _reference(shaft_disk_table)
    for k, w_ref in enumerate(ref):
        err = [rm.shaft_disk_critical_speeds(n, supports="bearings",
                                             support_stiffness=1e17)[k].speed - w_ref
               for n in MESHES]
        assert all(e > 0 for e in err) and all(a > b for a, b in zip(err, err[1:])), err


def test_ross_run_modal_finds_the_same_critical_speeds(ross):
    """Pure ROSS API (run_modal + root finding) agrees with the pencil solve."""
    r = rm.shaft_disk_rotor(4)
    for c in rm.synchronous_critical_speeds(r, 600.0):
        via_ross = rm.refine_with_run_modal(r, c.speed)
        assert via_ross.speed == pytest.approx(c.speed, rel=1e-9)
        assert via_ross.whirl == c.whirl  # ROSS's whirl_direction() label


def test_ross_converged_values_helper(ross, shaft_disk_table):
    vals = rm.ross_converged_values()
    assert len(vals) == 3
    for v, c16, (w_exact, whirl) in zip(vals, shaft_disk_table[16], rm.SHAFT_DISK_EXACT):
        assert v.n_el == 16 and v.whirl == whirl
        assert v.speed == c16.speed
        assert 0 < v.error_estimate < 1e-7
        assert 0 < v.extrapolated_error < 2e-8
        assert abs(v.speed - v.extrapolated) <= v.error_estimate * (1 + 1e-6)
        assert abs(v.extrapolated - w_exact) <= 0.005


# --------------------------------------------------------------------------
# dual rotor
# --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def dual4(ross):
    return rm.dual_rotor(4)


def test_dual_rotor_layout(ross, dual4):
    r = dual4
    assert isinstance(r, ross.CoAxialRotor)
    z = {name: zz for part in ("inner", "outer")
         for name, zz in zip(rm.DUAL_ROTOR[part]["nodes"], rm.DUAL_ROTOR[part]["z"])}
    for name, node in r.dtf_nodes.items():
        assert r.nodes_pos[node] == pytest.approx(z[name], abs=1e-12), name
    b4 = next(b for b in r.bearing_elements if b.tag == "B4")
    assert (b4.n, b4.n_link) == (r.dtf_nodes["z6"], r.dtf_nodes["z5"])
    assert {d.tag: d.n for d in r.disk_elements} == {
        t: r.dtf_nodes[v[0]] for t, v in rm.DUAL_ROTOR["disks"].items()}
    M, K, C, Gi, Go = rm.dual_rotor_matrices(r)
    assert np.allclose(Gi + Go, r.G(), rtol=0, atol=1e-15)
    assert np.abs(Gi).max() > 0 and np.abs(Go).max() > 0


def test_dual_rotor_helper_matches_ross_native_at_equal_speeds(dual4):
    """With speed ratio 1 our response equals ROSS's run_unbalance_response."""
    r = dual4
    speeds = np.linspace(100.0, 2000.0, 21)
    node = r.dtf_nodes["z7"]
    native = r.run_unbalance_response(node=node, unbalance_magnitude=1.0,
                                      unbalance_phase=0.3, frequency=speeds)
    X, Y = native.forced_resp[6 * node], native.forced_resp[6 * node + 1]
    T = np.stack([np.stack([X.real, -X.imag], -1), np.stack([Y.real, -Y.imag], -1)], -2)
    Am_native = np.linalg.svd(T, compute_uv=False)[:, 0]
    Am, whirl = rm.dual_rotor_unbalance_response(r, speeds, phase=0.3, probes=("z7",),
                                                 speed_ratio=1.0)["z7"]
    np.testing.assert_allclose(Am, Am_native, rtol=1e-7)
    np.testing.assert_allclose(whirl, np.imag(X * np.conj(Y)), rtol=1e-6)


def test_dual_rotor_published_peaks_and_forward_whirl(dual4):
    speeds = np.arange(50.0, 2001.0, 5.0)
    resp = rm.dual_rotor_unbalance_response(dual4, speeds)
    for probe in ("z7", "z4"):  # Disk 2 and Disk 4
        assert np.all(resp[probe][1] > 0), probe  # forward at every speed
        peaks = [p for p in rm.dual_rotor_peak_speeds(dual4, probe, 500.0, 1500.0)]
        assert len(peaks) == 2, peaks
        for p, published in zip(peaks, rm.DUAL_ROTOR["published_peaks"]):
            assert abs(p - published) < 1.0, (probe, peaks)


def test_dual_rotor_critical_speeds_converge(ross):
    table = {n: rm.dual_rotor_critical_speeds(n, 1300.0) for n in (1, 2, 4, 8)}
    whirls = [c.whirl for c in table[8]]
    assert whirls == ["backward", "forward", "backward", "forward"]
    for k in range(len(whirls)):
        w = [table[n][k].speed for n in (1, 2, 4, 8)]
        assert all(a > b for a, b in zip(w, w[1:])), w
        assert [table[n][k].whirl for n in (1, 2, 4, 8)] == [whirls[k]] * 4
    # the forward ones are the published unbalance peaks (light damping)
    fwd = [c.speed for c in table[8] if c.whirl == "forward"]
    for f, published in zip(fwd, rm.DUAL_ROTOR["published_peaks"]):
        assert abs(f - published) < 1.0


def test_dual_rotor_unsymmetric_bearing_can_whirl_backward(ross):
    r = rm.dual_rotor(4, unsymmetric_bearing2=True)
    b2 = next(b for b in r.bearing_elements if b.tag == "B2")
    assert (b2.K(0)[0, 0], b2.K(0)[1, 1], b2.C(0)[1, 1]) == (1.75e7, 2.65e7, 2.65e2)
    speeds = np.arange(50.0, 2001.0, 5.0)
    resp = rm.dual_rotor_unbalance_response(r, speeds)
    assert any(np.any(resp[p][1] < 0) for p in ("z7", "z4"))


# --------------------------------------------------------------------------
# rotordtf against ROSS (issue 2): ROSS converges to rotordtf as h -> 0
# --------------------------------------------------------------------------

SHAFT_DISK_YAML = Path(__file__).resolve().parents[1] / "models" / "paper" / "shaft_disk.yaml"


@pytest.fixture(scope="module")
def shaft_disk_model():
    from rotordtf.model import load_model

    return load_model(SHAFT_DISK_YAML)


def test_ross_critical_speeds_converge_to_rotordtf(ross, shaft_disk_model, shaft_disk_table):
    """ROSS's n = 1, 2, 4, 8, 16 critical speeds approach rotordtf's monotonically
    (from above, h^4), the n = 16 gap is ROSS's own discretisation error, and
    rotordtf equals the Richardson-extrapolated FEM limit to 1e-8 relative."""
    from rotordtf.analysis.critical import critical_speeds

    ours = critical_speeds(shaft_disk_model, max_speed=600.0)
    assert ours.whirl == [w for _, w in rm.SHAFT_DISK_EXACT]
    refs = rm.ross_converged_values()
    assert len(ours.speeds) == len(refs) == 3
    for k, (w, ref) in enumerate(zip(ours.speeds, refs)):
        gap = [shaft_disk_table[n][k].speed - w for n in MESHES]
        assert all(g > 0 for g in gap), gap  # FEM is stiffer: from above
        assert all(a > b for a, b in zip(gap, gap[1:])), gap
        assert [shaft_disk_table[n][k].whirl for n in MESHES] == [ours.whirl[k]] * len(MESHES)
        # n = 16: ROSS - rotordtf is ROSS's discretisation error (estimated 2e-8..6e-8 rad/s)
        assert gap[-1] <= 1.5 * ref.error_estimate, (gap[-1], ref.error_estimate)
        # the extrapolated FEM limit is rotordtf's value
        assert abs(w - ref.extrapolated) <= 3 * ref.extrapolated_error + 1e-10 * w
        assert abs(w - ref.extrapolated) <= 1e-8 * w


def test_ross_eigenvalues_converge_to_rotordtf(ross, shaft_disk_model):
    """First 8 eigenvalues at 300 rad/s: ROSS (exact pinned supports, the
    Hermitian gyroscopic pencil on its matrices) converges to rotordtf."""
    from rotordtf.analysis.eigen import eigen

    speed = 300.0
    ours = eigen(shaft_disk_model, speed, modes=8)
    lam = ours.eigenvalues
    assert len(lam) == 8
    assert np.all(np.abs(lam.real) <= 1e-12 * np.abs(lam))  # undamped: on the axis
    w = lam.imag
    table = {n: rm.shaft_disk_eigenfrequencies(n, speed, 8) for n in (*MESHES, 32)}
    extrap = table[32] + (table[32] - table[16]) / 15.0
    extrap_err = np.abs(extrap - (table[16] + (table[16] - table[8]) / 15.0))
    for k in range(8):
        gap = [table[n][k] - w[k] for n in MESHES]
        assert all(g > 0 for g in gap), (k, gap)
        assert all(a > b for a, b in zip(gap, gap[1:])), (k, gap)
    # n = 16 error is the FEM's: ~1e-10 (modes 1-4) .. 3e-5 relative (mode 8)
    np.testing.assert_array_less(np.abs(table[16] - w) / w, 5e-5)
    np.testing.assert_array_less(np.abs(w - extrap), 3 * extrap_err + 1e-10 * w)
    np.testing.assert_array_less(np.abs(w - extrap) / w, 1e-8)
