"""Harmonic response (issue 5): closed forms, the dual rotor peaks, anisotropy, FRF vs eigen, AF/SM."""

import math

import numpy as np
import pytest
import scipy.optimize

from rotordtf.analysis import api684, harmonic
from rotordtf.analysis.eigen import eigen
from rotordtf.analysis.locations import LocationError, parse_locations
from rotordtf.analysis.ranges import RangeError, parse_list, parse_range
from rotordtf.model import ModelError, dump_model, load_model, loads_model
from rotordtf.model.loads import HarmonicForce, Unbalance

L, D, E = 0.5, 0.02, 2e11
I_SEC = math.pi / 64 * D**4
M_DISK, ME = 10.0, 1e-4


def jeffcott_yaml(kxx=1e6, kyy=1e6, cxx=50.0, cyy=50.0, extra=""):
    """Disk at mid-span of a massless (rho = 0) shaft on two equal bearings."""
    return f"""name: jeffcott
materials:
  light: {{E: {E}, rho: 0}}
rotors:
  - name: shaft
    nodes: [{{id: n0, z: 0}}, {{id: n1, z: {L / 2}}}, {{id: n2, z: {L}}}]
    segments:
      - {{id: s1, from: n0, to: n1, material: light, d_outer: {D}}}
      - {{id: s2, from: n1, to: n2, material: light, d_outer: {D}}}
disks: [{{id: D, node: n1, m: {M_DISK}, Id: 0.05, Ip: 0.1}}]
bearings:
  - {{id: B0, node: n0, kxx: {kxx}, kyy: {kyy}, cxx: {cxx}, cyy: {cyy}}}
  - {{id: B2, node: n2, kxx: {kxx}, kyy: {kyy}, cxx: {cxx}, cyy: {cyy}}}
unbalances: [{{node: n1, me: {ME}}}]
{extra}"""


def jeffcott_closed(w, k, c):
    """Disk displacement per plane: x = h P / (1 - m w² h), h = 1/(2(k + jwc)) + L³/(48 EI)."""
    h = 1 / (2 * (k + 1j * w * c)) + L**3 / (48 * E * I_SEC)
    return h / (1 - M_DISK * w * w * h)


def test_isotropic_disk_on_massless_shaft_matches_closed_form_forward_circle():
    model = loads_model(jeffcott_yaml())
    speeds = np.linspace(20, 800, 40)
    res = harmonic.unbalance(model, speeds, parse_locations(model, "n1"), moment_speeds=[])
    r = res.responses[0]
    p = ME * speeds**2
    x_exact = jeffcott_closed(speeds, 1e6, 50.0) * p
    np.testing.assert_allclose(r.disp[:, 0, 0], x_exact, rtol=1e-10)
    np.testing.assert_allclose(r.disp[:, 0, 2], -1j * x_exact, rtol=1e-10)
    np.testing.assert_allclose(r.ellipse.minor[:, 0] / r.ellipse.major[:, 0], 1.0, rtol=1e-10)
    np.testing.assert_allclose(r.ellipse.indicator[:, 0], 1.0, atol=1e-10)
    assert set(r.ellipse.whirl.ravel()) == {"forward"}
    # the refined peak is the maximum of the closed form
    best = scipy.optimize.minimize_scalar(lambda w: -abs(jeffcott_closed(w, 1e6, 50.0)) * w * w,
                                          bounds=(200, 400), method="bounded", options={"xatol": 1e-10})
    assert len(res.peaks) == 1 and res.peaks[0].speed == pytest.approx(best.x, rel=1e-7)
    # orbit: a forward circle of radius |X|
    orb = harmonic.orbit(model, 300.0, parse_locations(model, "n1"))
    pts = orb.points[0][0]
    np.testing.assert_allclose(np.hypot(pts[:, 0], pts[:, 1]), abs(jeffcott_closed(300.0, 1e6, 50.0)) * ME * 9e4,
                               rtol=1e-10)
    assert orb.ellipses[0].whirl[0] == "forward"
    cross = pts[0, 0] * pts[1, 1] - pts[0, 1] * pts[1, 0]
    assert cross > 0  # counter-clockwise, the sense of the +z spin


def test_ellipse_axes_are_the_singular_values_and_tilt_the_major_direction():
    rng = np.random.default_rng(3)
    x = rng.normal(size=20) + 1j * rng.normal(size=20)
    y = rng.normal(size=20) + 1j * rng.normal(size=20)
    e = harmonic.ellipse(x, y)
    for k in range(20):
        a = np.array([[x[k].real, -x[k].imag], [y[k].real, -y[k].imag]])
        u, sv, _ = np.linalg.svd(a)
        assert e.major[k] == pytest.approx(sv[0], rel=1e-12)
        assert e.minor[k] == pytest.approx(sv[1], rel=1e-12, abs=1e-14)
        direction = np.array([math.cos(e.tilt[k]), math.sin(e.tilt[k])])
        assert abs(direction @ u[:, 0]) == pytest.approx(1.0, rel=1e-10)
        assert np.sign(e.indicator[k]) == np.sign(np.linalg.det(a))


def test_dual_rotor_peaks_at_765_and_1244_forward_everywhere():
    model = load_model("models/paper/dual_rotor.yaml")
    res = harmonic.unbalance(model, np.linspace(100, 1500, 141), parse_locations(model, "z7,z4"),
                             unbalances=[Unbalance(node="z7", me=1.0)], moment_speeds=[])
    assert len(res.responses) == 1 and res.responses[0].excitation.ratio == 1.0
    for loc in ("z7", "z4"):
        speeds = sorted(p.speed for p in res.peaks if p.location == loc)
        assert len(speeds) == 2
        assert speeds[0] == pytest.approx(765.0, rel=1e-3)
        assert speeds[1] == pytest.approx(1244.4, rel=1e-3)
    assert all(p.whirl == "forward" for p in res.peaks)
    ell = res.responses[0].ellipse
    assert set(ell.whirl.ravel()) == {"forward"} and ell.indicator.min() > 0.99


def test_unbalances_on_rotors_of_different_speeds_are_separate_excitations():
    model = load_model("models/paper/dual_rotor.yaml")
    ubs = [Unbalance(node="z7", me=1e-4), Unbalance(node="z3", me=1e-4, phase=90)]
    excs = harmonic.excitations(model, ubs, [])
    assert [e.ratio for e in excs] == [1.0, 1.5] and "outer" in excs[1].label
    res = harmonic.unbalance(model, np.linspace(200, 1000, 9), parse_locations(model, "z3"),
                             unbalances=ubs, moment_speeds=[])
    np.testing.assert_allclose(res.responses[1].freqs, 1.5 * res.speeds)
    # superposition: each excitation alone equals its part of the sum
    alone = harmonic.unbalance(model, res.speeds, parse_locations(model, "z3"), unbalances=ubs[1:], moment_speeds=[])
    np.testing.assert_allclose(alone.responses[0].disp, res.responses[1].disp, rtol=1e-12)
    orb = harmonic.orbit(model, 800.0, parse_locations(model, "z3"), unbalances=ubs)
    assert orb.combined is not None  # the sum only as a time signal, over the common period (2 turns)
    assert orb.combined_t[-1] == pytest.approx(2 * 2 * math.pi / 800.0)


def test_anisotropic_bearings_elliptic_and_backward_between_split_criticals():
    kxx, kyy, c = 2e5, 1e6, 5.0
    model = loads_model(jeffcott_yaml(kxx, kyy, c, c))
    h0 = lambda k: 1 / (2 * k) + L**3 / (48 * E * I_SEC)  # noqa: E731
    wx, wy = 1 / math.sqrt(M_DISK * h0(kxx)), 1 / math.sqrt(M_DISK * h0(kyy))
    speeds = np.linspace(0.5 * wx, 1.5 * wy, 121)
    res = harmonic.unbalance(model, speeds, parse_locations(model, "n1"), moment_speeds=[])
    r = res.responses[0]
    p = ME * speeds**2
    np.testing.assert_allclose(r.disp[:, 0, 0], jeffcott_closed(speeds, kxx, c) * p, rtol=1e-10)
    np.testing.assert_allclose(r.disp[:, 0, 2], -1j * jeffcott_closed(speeds, kyy, c) * p, rtol=1e-10)
    words = r.ellipse.whirl[:, 0]
    inside = (speeds > wx * 1.02) & (speeds < wy * 0.98)
    outside = (speeds < wx * 0.98) | (speeds > wy * 1.02)
    assert inside.sum() > 10 and set(words[inside]) == {"backward"}
    assert set(words[outside]) == {"forward"}
    assert np.all(r.ellipse.minor[:, 0] < 0.999 * r.ellipse.major[:, 0])  # elliptic everywhere
    # two peaks near the split critical speeds
    peaks = sorted(pk.speed for pk in res.peaks)
    assert len(peaks) == 2
    assert peaks[0] == pytest.approx(wx, rel=2e-3) and peaks[1] == pytest.approx(wy, rel=2e-3)


def test_response_inside_a_segment_equals_a_node_placed_there():
    text = open("models/paper/dual_rotor.yaml").read()
    seg = "      - {id: i2, from: z1, to: z6, material: steel, A: 7.2975e-4, I: 4.2373e-8}\n"
    assert seg in text
    split = text.replace(seg, seg.replace("to: z6", "to: zq") + seg.replace("i2", "i2b").replace("from: z1", "from: zq"))
    split = split.replace("      - {id: z6, z: 0.4064}\n", "      - {id: zq, z: 0.30}\n      - {id: z6, z: 0.4064}\n")
    base, with_node = loads_model(text), loads_model(split)
    speeds = np.array([150.0, 764.0, 1000.0, 1244.0, 1400.0])
    ubs = [Unbalance(node="z7", me=1e-4), Unbalance(node="z4", me=2e-4, phase=45)]
    a = harmonic.unbalance(base, speeds, parse_locations(base, "inner:0.30"), unbalances=ubs, moment_speeds=[])
    b = harmonic.unbalance(with_node, speeds, parse_locations(with_node, "zq"), unbalances=ubs, moment_speeds=[])
    assert parse_locations(with_node, "inner:0.3")[0].node == "zq"
    for ra, rb in zip(a.responses, b.responses):
        scale = np.abs(rb.disp).max(axis=1, keepdims=True)
        np.testing.assert_array_less(np.abs(ra.disp - rb.disp), 1e-10 * scale)


def test_frf_at_spin_zero_peaks_at_the_natural_frequencies():
    model = load_model("models/paper/shaft_disk.yaml")  # undamped
    nat = np.unique(np.round(eigen(model, 0.0, max_freq=6000).eigenvalues.imag, 6))
    grid = np.linspace(10, 6000, 600)
    res = harmonic.frf(model, grid, "n1", "x", parse_locations(model, "n1,shaft:0.05"))
    spacing = grid[1] - grid[0]
    for loc in ("n1", "shaft:0.05"):
        found = np.array(sorted(p.speed for p in res.peaks if p.location == loc))
        assert len(found) == len(nat)
        np.testing.assert_array_less(np.abs(found - nat), spacing)
        np.testing.assert_allclose(found, nat, rtol=1e-6)  # refined: far better than the grid
    # x force on an isotropic non-rotating rotor: a straight line along x
    assert np.abs(res.disp[..., 2]).max() < 1e-12 * np.abs(res.disp[..., 0]).max()


def test_frf_rotating_force_components():
    model = loads_model(jeffcott_yaml())
    grid = np.linspace(50, 600, 12)
    fw = harmonic.frf(model, grid, "n1", "forward", parse_locations(model, "n1"), speed=300.0)
    bw = harmonic.frf(model, grid, "n1", "backward", parse_locations(model, "n1"), speed=300.0)
    h = jeffcott_closed(grid, 1e6, 50.0)
    np.testing.assert_allclose(fw.ellipse.forward[:, 0], h, rtol=1e-10)
    np.testing.assert_allclose(np.abs(fw.ellipse.backward[:, 0]), 0, atol=1e-12 * np.abs(h).max())
    np.testing.assert_allclose(bw.ellipse.backward[:, 0], h, rtol=1e-10)
    assert set(fw.ellipse.whirl.ravel()) == {"forward"} and set(bw.ellipse.whirl.ravel()) == {"backward"}


SDOF_EXTRA = """supports: [{node: n0}, {node: n2}]
"""


def sdof_model(zeta, operating=""):
    """Disk on a massless pinned-pinned shaft with a damper (no stiffness) at the disk: exactly one DOF per plane."""
    ks = 48 * E * I_SEC / L**3
    c = 2 * zeta * math.sqrt(ks * M_DISK)
    text = jeffcott_yaml().split("bearings:")[0] + f"""bearings:
  - {{id: Dmp, node: n1, cxx: {c}, cyy: {c}}}
supports: [{{node: n0}}, {{node: n2}}]
unbalances: [{{node: n1, me: {ME}}}]
{operating}"""
    return loads_model(text), math.sqrt(ks / M_DISK), c, ks


def test_amplification_factor_half_power_on_a_single_dof_rotor():
    zeta = 0.02
    model, wn, c, ks = sdof_model(zeta)
    res = harmonic.unbalance(model, np.linspace(0.3 * wn, 2 * wn, 60), parse_locations(model, "n1"),
                             moment_speeds=[])
    (pk,) = res.peaks
    amp = lambda w: ME * w * w / abs(ks - M_DISK * w * w + 1j * c * w)  # noqa: E731
    assert pk.speed == pytest.approx(wn / math.sqrt(1 - 2 * zeta**2), rel=1e-8)
    level = amp(pk.speed) / math.sqrt(2)
    n1 = scipy.optimize.brentq(lambda w: amp(w) - level, 0.8 * wn, pk.speed, xtol=1e-13)
    n2 = scipy.optimize.brentq(lambda w: amp(w) - level, pk.speed, 1.2 * wn, xtol=1e-13)
    assert pk.n1 == pytest.approx(n1, rel=1e-9) and pk.n2 == pytest.approx(n2, rel=1e-9)
    assert pk.af == pytest.approx(pk.speed / (n2 - n1), rel=1e-8)
    assert pk.af == pytest.approx(1 / (2 * zeta), rel=0.01)
    assert pk.margin is None and any("operating" in w for w in res.warnings)
    # a half-power point outside the sweep: AF unknown, with the reason
    cut = harmonic.unbalance(model, np.linspace(0.99 * wn, 2 * wn, 60), parse_locations(model, "n1"),
                             moment_speeds=[])
    assert cut.peaks[0].af is None and "lower half-power point" in cut.peaks[0].af_note


def test_api684_separation_margin():
    zeta = 0.02
    for lo, status in ((1.25, "pass"), (1.10, "fail")):
        model, wn, _, _ = sdof_model(zeta)
        model, *_ = sdof_model(zeta, f"operating: {{min: {lo * wn}, max: {1.5 * wn}}}")
        res = harmonic.unbalance(model, np.linspace(0.5 * wn, 1.2 * wn, 40), parse_locations(model, "n1"),
                                 moment_speeds=[])
        m = res.peaks[0].margin
        af = res.peaks[0].af
        b = 17 * (1 - 1 / (af - 1.5))
        assert m.position == "below" and m.required_pct == pytest.approx(min(16, b))
        assert m.actual_pct == pytest.approx(100 * (lo * wn - res.peaks[0].speed) / res.peaks[0].speed)
        assert m.status == status
    above = api684.separation_margin(1300.0, 10.0, 500.0, 1000.0)
    assert above.position == "above" and above.required_pct == pytest.approx(min(26, 10 + 17 * (1 - 1 / 8.5)))
    assert above.actual_pct == pytest.approx(30.0) and above.status == "pass"
    assert api684.separation_margin(700.0, 2.0, 500.0, 1000.0).status == "not required"
    assert api684.separation_margin(700.0, 5.0, 500.0, 1000.0).status == "fail"
    assert api684.separation_margin(700.0, None, 500.0, 1000.0).status == "unknown"


def test_bending_moment_and_stress_along_the_shaft():
    model = loads_model(jeffcott_yaml(cxx=0.0, cyy=0.0))
    w = 200.0
    res = harmonic.unbalance(model, np.array([100.0, 200.0, 300.0]), parse_locations(model, "n1"),
                             moment_speeds=[w])
    (prof,) = res.moments
    x = jeffcott_closed(w, 1e6, 0.0) * ME * w * w
    # shaft force = bearing reactions: moment grows linearly to F L/4 at mid-span (F = 2 k x_b)
    xb = (ME * w * w + M_DISK * w * w * x) / (2 * 1e6)
    f = 2 * 1e6 * xb
    expected = np.abs(f) / 2 * np.minimum(prof.z, L - prof.z)
    np.testing.assert_allclose(prof.moment, expected, rtol=1e-8, atol=1e-9 * np.abs(expected).max())
    np.testing.assert_allclose(prof.stress, prof.moment * (D / 2) / I_SEC, rtol=1e-12)


def test_harmonic_force_tied_to_speed_with_power_law_equals_unbalance():
    model = loads_model(jeffcott_yaml())
    f = HarmonicForce(node="n1", fx={"amplitude": ME}, fy={"amplitude": ME, "phase": -90}, power=2)
    speeds = np.linspace(50, 500, 10)
    a = harmonic.unbalance(model, speeds, parse_locations(model, "n1"), unbalances=[], forces=[f], moment_speeds=[])
    b = harmonic.unbalance(model, speeds, parse_locations(model, "n1"), moment_speeds=[])
    scale = np.abs(b.responses[0].disp).max()
    np.testing.assert_allclose(a.responses[0].disp, b.responses[0].disp, rtol=1e-12, atol=1e-13 * scale)
    fixed = HarmonicForce(node="n1", fx=1.0, frequency="50 Hz")
    (exc,) = harmonic.excitations(model, [], [fixed])
    assert exc.ratio is None and exc.frequency == pytest.approx(100 * math.pi)


def test_loads_in_model_files_round_trip_and_cross_checks():
    text = jeffcott_yaml(extra="""forces:
  - {id: F1, node: n1, fx: 10, fy: {amplitude: "10 N", phase: -90}, order: 2, rotor: shaft}
  - {id: F2, node: n0, mx: {re: 1, im: 2}, frequency: "50 Hz"}
operating: {min: "2000 rpm", max: "3000 rpm"}
""").replace("me: 0.0001}", "me: '100 g*mm', phase: 30}")
    model = loads_model(text)
    assert model.unbalances[0].me == pytest.approx(1e-4) and model.unbalances[0].phase == 30
    assert model.forces[1].amplitudes()[1] == 1 + 2j
    assert loads_model(dump_model(model)) == model
    with pytest.raises(ModelError, match="unknown node 'n9'"):
        loads_model(text.replace("unbalances: [{node: n1", "unbalances: [{node: n9"))
    with pytest.raises(ModelError, match="unknown rotor 'rotr'"):
        loads_model(text.replace("rotor: shaft", "rotor: rotr"))
    with pytest.raises(ModelError, match="not both"):
        loads_model(text.replace('frequency: "50 Hz"', 'frequency: "50 Hz", order: 3'))


def test_ranges_and_locations():
    np.testing.assert_allclose(parse_range("0:20000rpm:3"), [0, 10000 * math.pi / 30, 20000 * math.pi / 30])
    np.testing.assert_allclose(parse_range("1 Hz:100Hz:3log"), 2 * math.pi * np.array([1, 10, 100]))
    np.testing.assert_allclose(parse_range("10:1000:3", log=True), [10, 100, 1000])
    np.testing.assert_allclose(parse_list("100, 2000 rpm"), [100, 2000 * math.pi / 30])
    for bad in ("0:100", "0:100:x", "100:0:5", "0:100:5log", "0:3 kg:4", "0:100:1x"):
        with pytest.raises(RangeError):
            parse_range(bad)
    model = load_model("models/paper/dual_rotor.yaml")
    assert [loc.label for loc in parse_locations(model, None)] == ["z1", "z7", "z3", "z4"]
    loc = parse_locations(model, "inner:0.30")[0]
    assert loc.node is None and loc.segment == "i2" and loc.rotor == 0
    assert parse_locations(model, "outer:0.3556")[0].node == "z4"
    assert parse_locations(model, "inner:12 in")[0].z == pytest.approx(0.3048)
    for bad, msg in (("z99", "unknown node"), ("innr:0.3", "unknown rotor"), ("outer:0.05", "no shaft"),
                     ("inner:abc", "inner:abc"), ("z7,,z4", "empty")):
        with pytest.raises(LocationError, match=msg):
            parse_locations(model, bad)
