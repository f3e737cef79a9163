"""rotordtf sweep executors: this process, local processes and a Dask LocalCluster give
byte-identical reports; a killed study resumes with no point lost or repeated."""

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from typer.testing import CliRunner

from rotordtf.cli import app

ROOT = Path(__file__).resolve().parents[1]
TWO_BEARINGS = ROOT / "models" / "catalogue" / "two_disk_bearings.yaml"
SHAFT_DISK = ROOT / "models" / "paper" / "shaft_disk.yaml"
STUDY = ["--set", "bearings.B1.kxx,bearings.B1.kyy,bearings.B2.kxx,bearings.B2.kyy=1e6:1e9:6log",
         "--collect", "critical:4,eigen:2", "--max-speed", "1000", "--no-plot"]

runner = CliRunner()
# the console script's entry (``rotordtf``), run by this interpreter
ENTRY = "import sys; from rotordtf.cli import app; sys.argv[0] = 'rotordtf'; app()"


def cli(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_local_processes_and_dask_cluster_identical(tmp_path):
    from dask.distributed import LocalCluster

    one, two, dask = tmp_path / "one", tmp_path / "two", tmp_path / "dask"
    res = cli("sweep", TWO_BEARINGS, *STUDY, "--jobs", "1", "--out", one)
    assert res.exit_code == 0, res.output
    res = cli("sweep", TWO_BEARINGS, *STUDY, "--jobs", "2", "--out", two)
    assert res.exit_code == 0, res.output
    assert "2 local processes" in res.output
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        res = cli("sweep", TWO_BEARINGS, *STUDY, "--scheduler", cluster.scheduler_address, "--out", dask)
    assert res.exit_code == 0, res.output
    assert "Dask scheduler" in res.output
    reference = (one / "sweep.csv").read_bytes()
    assert len(reference.splitlines()) == 7
    for other in (two, dask):
        assert (other / "sweep.csv").read_bytes() == reference
        assert (other / "sweep.json").read_bytes() == (one / "sweep.json").read_bytes()


def test_unreachable_scheduler_exit_2(tmp_path, monkeypatch):
    from rotordtf.sweep import study

    monkeypatch.setattr(study, "CONNECT_TIMEOUT", "1s")
    res = cli("sweep", TWO_BEARINGS, *STUDY, "--scheduler", "tcp://127.0.0.1:9", "--out", tmp_path / "x")
    assert res.exit_code == 2
    assert "cannot connect" in res.output and not (tmp_path / "x").exists()


def _rows(path: Path) -> list[list[str]]:
    text = path.read_text() if path.exists() else ""
    lines = text.split("\n")[1:-1]  # header; a last line without '\n' is unfinished
    return [next(csv.reader([ln])) for ln in lines if ln]


def test_killed_study_resumes_without_loss_or_repeat(tmp_path):
    out = tmp_path / "study"
    n = 60
    args = [sys.executable, "-c", ENTRY, "sweep", str(SHAFT_DISK), "--set", f"disks.disk.m=8:24:{n}",
            "--collect", "critical:2", "--max-speed", "400", "--jobs", "2", "--no-plot", "--out", str(out)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True,
                            cwd=ROOT)
    deadline = time.time() + 120
    try:
        while len(_rows(out / "sweep.csv")) < 8:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.time() < deadline, "no rows written in time"
            time.sleep(0.05)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the study and its worker processes
        proc.wait()
    kept = _rows(out / "sweep.csv")
    assert 8 <= len(kept) < n, "the study finished before it could be interrupted"
    kept_index = [int(r[0]) for r in kept]
    assert len(set(kept_index)) == len(kept_index)

    res = cli("sweep", SHAFT_DISK, *args[args.index("--set"):args.index("--jobs")], "--jobs", "2", "--no-plot",
              "--out", out, "--resume")
    assert res.exit_code == 0, res.output
    assert f"resumed: {len(kept)} points already finished, {n - len(kept)} computed" in res.output
    final = list(csv.reader(open(out / "sweep.csv", newline="")))[1:]
    assert [int(r[0]) for r in final] == list(range(n))  # none lost, none repeated, point order
    by_index = {int(r[0]): r for r in final}
    for row in kept:
        assert by_index[int(row[0])] == row  # finished rows kept as written
    assert all(r[-1] == "ok" for r in final)

    fresh = tmp_path / "fresh"  # the same study in one go: the same bytes
    res = cli("sweep", SHAFT_DISK, *args[args.index("--set"):args.index("--jobs")], "--jobs", "2", "--no-plot",
              "--out", fresh)
    assert res.exit_code == 0, res.output
    assert (fresh / "sweep.csv").read_bytes() == (out / "sweep.csv").read_bytes()
    assert (fresh / "sweep.json").read_bytes() == (out / "sweep.json").read_bytes()


def test_resume_refuses_another_study(tmp_path):
    base = ["sweep", SHAFT_DISK, "--collect", "critical:1", "--max-speed", "400", "--jobs", "1", "--no-plot",
            "--out", tmp_path]
    assert cli(*base, "--set", "disks.disk.m=10,12").exit_code == 0
    res = cli(*base, "--set", "disks.disk.m=10,13", "--resume")
    assert res.exit_code == 2 and "defined differently" in res.output
    res = cli(*base, "--set", "disks.disk.m=10,12", "--resume")
    assert res.exit_code == 0 and "resumed: 2 points already finished, 0 computed" in res.output
