"""rotordtf sweep: paths, ranges, designs, results equal to the analyses point by point,
Monte Carlo reproducibility, bad input rejected before any work (exit 2)."""

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rotordtf.analysis.cmap import critical_map
from rotordtf.analysis.critical import critical_speeds
from rotordtf.analysis.eigen import eigen
from rotordtf.cli import app
from rotordtf.model import Model, load_model
from rotordtf.report.writers import fmt
from rotordtf.sweep import SweepError, prepare, run
from rotordtf.sweep.params import parse_param, resolve_path

ROOT = Path(__file__).resolve().parents[1]
TWO_BEARINGS = ROOT / "models" / "catalogue" / "two_disk_bearings.yaml"
DUAL = ROOT / "models" / "paper" / "dual_rotor.yaml"
SHAFT_DISK = ROOT / "models" / "paper" / "shaft_disk.yaml"
ALL_BEARINGS = "bearings.B1.kxx,bearings.B1.kyy,bearings.B2.kxx,bearings.B2.kyy"
KS = "1e6:1e9:5log"

runner = CliRunner()


def cli(*args):
    return runner.invoke(app, [str(a) for a in args])


def read(path):
    return list(csv.DictReader(open(path, newline="")))


def edited(model, **bearing_k):
    """An independent edit: model_copy, set attributes, re-validate."""
    m = model.model_copy(deep=True)
    for b in m.bearings:
        if b.id in bearing_k:
            b.kxx = b.kyy = bearing_k[b.id]
    return Model.model_validate(m.model_dump(by_alias=True))


# -- paths and values ----------------------------------------------------------

def test_paths_by_id_with_si_units():
    m = load_model(DUAL)
    t = resolve_path(m, "bearings.B2.kyy")
    assert (t.keys, t.unit, t.value) == (("bearings", 1, "kyy"), "N/m", 1.75e7)
    assert resolve_path(m, "disks.D1.m").unit == "kg"
    assert resolve_path(m, "rotors.outer.ratio").value == 1.5
    assert resolve_path(m, "segments.o2.A").keys == ("rotors", 1, "segments", 1, "A")
    assert resolve_path(m, "intershaft_bearings.B4.kxx").value == 0.875e7
    assert resolve_path(m, "materials.steel.E").unit == "Pa"
    assert resolve_path(m, "nodes.z7.z").unit == "m"
    assert resolve_path(m, "bearings.0.cxx").unit == "N*s/m"


@pytest.mark.parametrize("path, words", [
    ("bearings.B9.kxx", ["no item 'B9'", "B1, B2, B3"]),
    ("bearings.B1.kxz", ["unknown field 'kxz'", "fields:"]),
    ("materials.stel.E", ["did you mean 'steel'"]),
    ("bearings.B1.node", ["expected the path of a number", "is text"]),
    ("rotors.inner", ["is a mapping"]),
    ("segments.q1.A", ["no segment with id 'q1'"]),
    ("disks.D1.m.x", ["is a number"]),
])
def test_bad_paths_say_why(path, words):
    with pytest.raises(SweepError) as exc:
        resolve_path(load_model(DUAL), path)
    for w in words:
        assert w in str(exc.value)


def test_ranges_units_lists_and_distributions():
    m = load_model(DUAL)
    p = parse_param(m, "bearings.B1.kxx,bearings.B1.kyy=1e5lbf/in:2e5lbf/in:3")
    assert p.column == "bearings.B1.kxx+bearings.B1.kyy_N_m"
    assert p.values == pytest.approx([1.751268e7, 2.626903e7, 3.502537e7], rel=1e-6)
    assert parse_param(m, "disks.D1.m=1:100:3log").values == pytest.approx([1, 10, 100])
    assert parse_param(m, "disks.D1.m=1,2 lb").values == pytest.approx([1, 0.90718474])
    assert parse_param(m, "disks.D1.m=normal(10 kg, 200 g)").dist == {"mean": 10.0, "sd": pytest.approx(0.2)}
    assert parse_param(m, "bearings.B2.kyy=normal(1.75e7, 5%)").dist["sd"] == pytest.approx(8.75e5)
    assert parse_param(m, "disks.D1.m=uniform(10, 11)").dist == {"low": 10.0, "high": 11.0}


@pytest.mark.parametrize("spec, words", [
    ("disks.D1.m=1:2", ["START:STOP:N"]),
    ("disks.D1.m=2:1:3", ["STOP > START"]),
    ("disks.D1.m=0:1:3log", ["START > 0"]),
    ("disks.D1.m=1 m:2:3", ["expected a mass", "which is a length"]),
    ("disks.D1.m=normal(10)", ["normal(MEAN, SD)"]),
    ("disks.D1.m=gauss(1, 2)", ["unknown distribution"]),
    ("disks.D1.m=uniform(3, 1)", ["HIGH > LOW"]),
    ("disks.D1.m", ["expected PATH=RANGE"]),
    ("disks.D1.m,bearings.B1.kxx=1:2:3", ["share one unit"]),
])
def test_bad_specs_say_why(spec, words):
    with pytest.raises(SweepError) as exc:
        parse_param(load_model(DUAL), spec)
    for w in words:
        assert w in str(exc.value)


def test_designs_grid_paired_and_their_errors():
    m = load_model(SHAFT_DISK)
    s = prepare(m, ["disks.disk.m=10:20:3", "disks.disk.Id=0.09:0.1:2"], ["critical:1"], grid=True, check=False)
    assert s.design == "grid" and s.points.shape == (6, 2)
    assert s.points[:, 0].tolist() == [10, 10, 15, 15, 20, 20]  # first --set slowest
    s = prepare(m, ["disks.disk.m=10:20:3", "disks.disk.Id=0.09:0.1:3", "disks.disk.Ip=0.2"], ["critical"],
                check=False)
    assert s.design == "paired" and s.points[:, 2].tolist() == [0.2] * 3
    for sets, kw, words in [
        (["disks.disk.m=10:20:3", "disks.disk.Id=0.09:0.1:2"], {}, "--grid"),
        (["disks.disk.m=normal(16, 1%)"], {}, "--samples"),
        (["disks.disk.m=10:20:3"], {"samples": 4}, "Monte Carlo"),
        (["disks.disk.m=1:2:3", "disks.disk.m=3"], {}, "already set"),
    ]:
        with pytest.raises(SweepError, match=words):
            prepare(m, sets, ["critical"], check=False, **kw)
    with pytest.raises(SweepError, match="eigen:N"):
        prepare(m, ["disks.disk.m=1:2:2"], ["eigen"], check=False)
    with pytest.raises(SweepError, match="unknown"):
        prepare(m, ["disks.disk.m=1:2:2"], ["crit"], check=False)


# -- results ------------------------------------------------------------------

@pytest.fixture(scope="module")
def bearing_sweep(tmp_path_factory):
    """The two-bearing catalogue model, both bearings' stiffness swept (5 points, this process)."""
    out = tmp_path_factory.mktemp("bearing_sweep")
    res = cli("sweep", TWO_BEARINGS, "--set", f"{ALL_BEARINGS}={KS}", "--collect", "critical:4",
              "--max-speed", "1000", "--jobs", "1", "--out", out)
    assert res.exit_code == 0, res.output
    return out


def test_sweep_equals_critical_speeds_point_by_point(bearing_sweep):
    model = load_model(TWO_BEARINGS)
    rows = read(bearing_sweep / "sweep.csv")
    assert [r["point"] for r in rows] == ["0", "1", "2", "3", "4"]
    col = f"{ALL_BEARINGS.replace(',', '+')}_N_m"
    for r, k in zip(rows, np.geomspace(1e6, 1e9, 5)):
        assert r[col] == fmt(k)
        ref = critical_speeds(edited(model, B1=k, B2=k), max_speed=1000)
        assert int(r["n_critical"]) == len(ref.speeds)
        for j in range(min(4, len(ref.speeds))):
            assert r[f"crit{j + 1}_rad_s"] == fmt(ref.speeds[j])  # to the last digit written
            assert r[f"crit{j + 1}_whirl"] == ref.whirl[j]
        assert r["status"] == "ok"


def test_sweep_reproduces_the_critical_speed_map(bearing_sweep):
    rows = read(bearing_sweep / "sweep.csv")
    cmap = critical_map(load_model(TWO_BEARINGS), np.geomspace(1e6, 1e9, 5), max_speed=1000)
    for r, point in zip(rows, cmap.points):
        got = [r[f"crit{j + 1}_rad_s"] for j in range(4) if r[f"crit{j + 1}_rad_s"]]
        assert got == [fmt(w) for w in point.speeds[:4]]
        assert [r[f"crit{j + 1}_whirl"] for j in range(len(got))] == point.whirl[:4]


def test_sweep_json_and_plot(bearing_sweep):
    doc = json.load(open(bearing_sweep / "sweep.json"))
    assert doc["analysis"] == "sweep" and len(doc["model"]["sha256"]) == 64
    assert doc["rotordtf_version"] and doc["results"]["complete"] is True
    st = doc["settings"]
    assert st["design"] == "paired" and st["points"] == 5
    assert st["sets"][0]["paths"] == ALL_BEARINGS.split(",") and st["sets"][0]["log"] is True
    assert st["collect"] == [{"name": "critical", "count": 4, "max_speed": 1000.0, "sync_rotor": None}]
    assert (bearing_sweep / "sweep.png").stat().st_size > 1000


def test_eigen_collect_equals_eigen(tmp_path):
    model = load_model(SHAFT_DISK)
    study = prepare(model, ["disks.disk.m=12,16"], ["eigen:3"], options={"speed": 100.0})
    res = run(study, tmp_path, jobs=1, plot=False)
    rows = read(res.csv)
    for r, mass in zip(rows, (12.0, 16.0)):
        m = model.model_copy(deep=True)
        m.disks[0].m = mass
        ref = eigen(Model.model_validate(m.model_dump(by_alias=True)), 100.0, modes=3)
        assert [r[f"eig{k}_freq_hz"] for k in (1, 2, 3)] == [fmt(f) for f in ref.freq_hz]
        assert [r[f"eig{k}_whirl"] for k in (1, 2, 3)] == ref.whirl


def test_monte_carlo_reproducible_with_seed(tmp_path):
    args = ["sweep", SHAFT_DISK, "--set", "disks.disk.m=normal(16.47, 3%)", "--set",
            "materials.steel.E=uniform(1.9e11, 2.1e11)", "--samples", "5", "--collect", "critical:2",
            "--max-speed", "400", "--jobs", "1"]
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    assert cli(*args, "--seed", "7", "--out", a).exit_code == 0
    assert cli(*args, "--seed", "7", "--out", b).exit_code == 0
    assert cli(*args, "--seed", "8", "--out", c).exit_code == 0
    assert (a / "sweep.csv").read_bytes() == (b / "sweep.csv").read_bytes()
    assert (a / "sweep.json").read_bytes() == (b / "sweep.json").read_bytes()
    assert (a / "sweep.csv").read_bytes() != (c / "sweep.csv").read_bytes()
    rng = np.random.default_rng(7)
    mass, modulus = rng.normal(16.47, 0.03 * 16.47, 5), rng.uniform(1.9e11, 2.1e11, 5)
    rows = read(a / "sweep.csv")
    assert [r["disks.disk.m_kg"] for r in rows] == [fmt(x) for x in mass]
    assert [r["materials.steel.E_Pa"] for r in rows] == [fmt(x) for x in modulus]
    doc = json.load(open(a / "sweep.json"))
    assert doc["settings"]["seed"] == 7 and doc["settings"]["design"] == "samples"
    assert (a / "sweep.png").exists()


def test_grid_heat_map(tmp_path):
    res = cli("sweep", SHAFT_DISK, "--set", "disks.disk.m=10:20:3", "--set", "disks.disk.Id=0.05:0.1:2",
              "--grid", "--collect", "critical:2", "--max-speed", "400", "--jobs", "1", "--out", tmp_path)
    assert res.exit_code == 0, res.output
    rows = read(tmp_path / "sweep.csv")
    assert len(rows) == 6 and (tmp_path / "sweep.png").exists()


@pytest.mark.parametrize("args, words", [
    (["--set", "bearings.B7.kxx=1e7:2e7:3"], "no item 'B7'"),
    (["--set", "bearings.B1.kxx=2e7:1e7:3"], "STOP > START"),
    (["--set", "bearings.B1.kxx=1e7:2e7:x"], "point count N"),
    (["--set", "bearings.B1.kxx=normal(2e7)"], "normal(MEAN, SD)"),
    (["--set", "bearings.B1.kxx=normal(2e7, 5%)"], "--samples"),
    (["--set", "bearings.B1.kxx=1e7:2e7:3", "--samples", "4"], "Monte Carlo"),
    (["--set", "materials.steel.E=0:2e11:3"], "point 0"),  # E = 0: not a valid model
    (["--set", "segments.s1.d_inner=0:0.06:3"], "point 2"),  # bore > d_outer at the last point
    (["--set", "bearings.B1.kxx=1e7:2e7:3", "--collect", "modes"], "unknown"),
])
def test_bad_input_exit_2_before_any_work(tmp_path, args, words):
    if "--collect" not in args:
        args = args + ["--collect", "critical"]
    res = cli("sweep", TWO_BEARINGS, *args, "--out", tmp_path / "out")
    assert res.exit_code == 2, res.output
    assert words in " ".join(res.output.split())
    assert "Traceback" not in res.output
    assert not (tmp_path / "out").exists()  # nothing written, nothing computed


def test_failed_point_recorded_exit_1(tmp_path, monkeypatch):
    from rotordtf.sweep import collect as collectors

    real = collectors._RUN["critical"]

    def flaky(model, spec):
        if model.disks[0].m > 15:
            raise RuntimeError("boom")
        return real(model, spec)

    monkeypatch.setitem(collectors._RUN, "critical", flaky)
    res = cli("sweep", SHAFT_DISK, "--set", "disks.disk.m=10,20", "--collect", "critical:1",
              "--max-speed", "400", "--jobs", "1", "--out", tmp_path)
    assert res.exit_code == 1
    rows = read(tmp_path / "sweep.csv")
    assert rows[0]["status"] == "ok" and rows[1]["status"] == "failed: RuntimeError: boom"
    assert rows[1]["crit1_rad_s"] == ""
    doc = json.load(open(tmp_path / "sweep.json"))
    assert doc["results"]["failed"] == [{"point": 1, "status": "failed: RuntimeError: boom"}]


def test_peaks_collect_equals_unbalance_response(tmp_path):
    from rotordtf.analysis import harmonic
    from rotordtf.analysis.locations import default_locations

    model = load_model(ROOT / "models" / "harmonic" / "dual_rotor_unbalance.yaml")
    study = prepare(model, ["bearings.B2.kxx,bearings.B2.kyy=1.75e7,2e7"], ["peaks:2"],
                    options={"speeds": np.linspace(600, 1400, 33)})
    rows = read(run(study, tmp_path, jobs=1, plot=False).csv)
    for r, k in zip(rows, (1.75e7, 2e7)):
        m = model.model_copy(deep=True)
        m.bearings[1].kxx = m.bearings[1].kyy = k
        m = Model.model_validate(m.model_dump(by_alias=True))
        ref = harmonic.unbalance(m, np.linspace(600, 1400, 33), default_locations(m), moment_speeds=[])
        top = max(ref.peaks, key=lambda p: p.amplitude)
        assert r["peak1_rad_s"] == fmt(top.speed) and r["peak1_af"] == fmt(top.af)
        assert r["peak1_location"] == top.location and r["n_peaks"] == "2"
    assert float(rows[0]["peak1_rad_s"]) == pytest.approx(765, abs=1)  # the published 765 and 1244 rad/s
    assert float(rows[0]["peak2_rad_s"]) == pytest.approx(1244, abs=1)


def test_onset_collect(tmp_path):
    res = cli("sweep", TWO_BEARINGS, "--set", "bearings.B1.kxy,bearings.B2.kxy=0,4e6", "--collect", "onset",
              "--speeds", "50:1500:6", "--jobs", "1", "--no-plot", "--out", tmp_path)
    assert res.exit_code == 0, res.output
    rows = read(tmp_path / "sweep.csv")
    assert [r["onset_status"] for r in rows] == ["stable", "unstable_at_start"]
    assert rows[1]["onset_rad_s"] == "50"
    res = cli("sweep", TWO_BEARINGS, "--set", "bearings.B1.kxy=0,1", "--collect", "onset", "--out", tmp_path)
    assert res.exit_code == 2 and "--speeds" in res.output
