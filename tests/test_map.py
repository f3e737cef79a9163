"""Undamped critical speed map (issue 6): stiff and soft limits, CLI."""

import csv

import numpy as np
import pytest
from typer.testing import CliRunner

from rotordtf.analysis.cmap import critical_map, with_stiffness
from rotordtf.analysis.critical import critical_speeds
from rotordtf.cli import app
from rotordtf.model import load_model, loads_model

CATALOGUE = "models/catalogue/two_disk_bearings.yaml"


def pinned_version():
    text = open(CATALOGUE).read()
    head, _ = text.split("bearings:\n")
    return loads_model(head + "supports:\n  - {node: n0}\n  - {node: n3}\n")


def rigid_body_speeds(model):
    """Synchronous critical speeds of the rotor as a rigid body on its (isotropic) bearing springs.

    Generalised eigenproblem K x = Ω² (M - jG) x on [u, θx, v, θy] at the mass centre
    (s = jΩ in K + s² M + s Ω G)."""
    rotor = model.rotors[0]
    seg, mat = rotor.segments[0], model.materials["steel"]
    z = {n.id: n.z for n in rotor.nodes}
    length = z["n3"] - z["n0"]
    ra, ri = mat.rho * seg.area, mat.rho * seg.inertia
    mass = ra * length + sum(d.m for d in model.disks)
    zc = (ra * length * length / 2 + sum(d.m * z[d.node] for d in model.disks)) / mass
    i_d = (ra * length**3 / 12 + ra * length * (length / 2 - zc) ** 2 + ri * length
           + sum(d.Id + d.m * (z[d.node] - zc) ** 2 for d in model.disks))
    i_p = 2 * ri * length + sum(d.Ip for d in model.disks)
    m = np.diag([mass, i_d, mass, i_d]).astype(complex)
    g = np.zeros((4, 4), complex)
    g[1, 3], g[3, 1] = i_p, -i_p
    k = np.zeros((4, 4))
    for b in model.bearings:
        e = z[b.node] - zc  # u_b = u + e θy, v_b = v - e θx
        tx = np.array([1, 0, 0, e])
        ty = np.array([0, -e, 1, 0])
        k += b.kxx * np.outer(tx, tx) + b.kyy * np.outer(ty, ty)
    import scipy.linalg

    w2 = scipy.linalg.eigvals(k, m - 1j * g)
    w2 = w2[np.abs(w2.imag) < 1e-9 * np.abs(w2) + 1e-12]
    return np.sort(np.sqrt(w2.real[w2.real > 0]))


def test_map_tends_to_pinned_supports_as_stiffness_grows():
    model = load_model(CATALOGUE)
    pinned = critical_speeds(pinned_version(), max_speed=1000.0)
    res = critical_map(model, [1e11], max_speed=1000.0)
    np.testing.assert_allclose(res.points[0].speeds, pinned.speeds, rtol=1e-4)
    assert res.points[0].whirl == pinned.whirl


@pytest.mark.parametrize("k", [1e2, 1e3])
def test_map_tends_to_rigid_body_values_as_stiffness_falls(k):
    model = load_model(CATALOGUE)
    rigid = rigid_body_speeds(with_stiffness(model, k, ["B1", "B2"]))
    assert len(rigid) == 4  # bounce (forward, backward: equal) and conical (backward, forward)
    res = critical_map(model, [k], max_speed=1.2 * rigid.max())
    np.testing.assert_allclose(res.points[0].speeds, rigid, rtol=3e-3 * k / 1e3)


def test_map_named_bearing_and_monotone_growth():
    model = load_model(CATALOGUE)
    ks = np.geomspace(1e6, 1e9, 4)
    res = critical_map(model, ks, bearings=["B2"], max_speed=400.0)
    first = [p.speeds[0] for p in res.points]
    assert np.all(np.diff(first) > 0)  # stiffer bearing, higher critical speed
    assert res.bearings == ["B2"]
    with pytest.raises(ValueError, match="unknown bearing"):
        critical_map(model, ks, bearings=["B9"])


def test_cli_map_writes_csv_and_loglog_png(tmp_path):
    runner = CliRunner()
    res = runner.invoke(app, ["map", CATALOGUE, "--stiffness", "1e5:1e9:5", "--max-speed", "900",
                              "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    rows = list(csv.DictReader(open(tmp_path / "map.csv")))
    assert list(rows[0]) == ["stiffness_n_m", "index", "speed_rad_s", "speed_rpm", "whirl"]
    ks = sorted({float(r["stiffness_n_m"]) for r in rows})
    np.testing.assert_allclose(ks, np.geomspace(1e5, 1e9, 5))  # log spaced by default
    assert (tmp_path / "map.png").stat().st_size > 10000
    bad = runner.invoke(app, ["map", CATALOGUE, "--stiffness", "1e5:1e9:5", "--bearings", "B7",
                              "--out", str(tmp_path)])
    assert bad.exit_code == 2 and "B7" in bad.output
