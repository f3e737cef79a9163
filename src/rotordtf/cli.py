"""The ``rotordtf`` command line (typer): thin, dispatches to model → analysis → report.

Exit codes (conventions.md): 0 success, 1 the analysis ran but a check
failed, 2 bad input or usage.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console
from rich.table import Table

from . import __version__

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Exact rotor dynamics by the distributed transfer function method.")
console = Console()
err_console = Console(stderr=True)


class BadInput(Exception):
    """Bad input or usage: printed without a traceback, exit code 2."""


def fail(message: str, code: int = 2):
    err_console.print(f"[bold red]error:[/] {message}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def load(path: Path):
    """Load a model file or exit 2 with every located error."""
    from .model import ModelError, load_model

    try:
        model = load_model(path)
    except ModelError as exc:
        for line in exc.errors:
            err_console.print(line, highlight=False, soft_wrap=True, markup=False)
        raise typer.Exit(2)
    for w in model.warnings:
        err_console.print(f"[yellow]warning:[/] {w}", highlight=False, soft_wrap=True)
    return model


def quantity(text: Optional[str], unit: str, name: str) -> Optional[float]:
    """A command-line quantity (SI number or unit string) in ``unit``, or exit 2."""
    if text is None:
        return None
    from .model import QuantityError, parse_quantity

    try:
        return parse_quantity(text.strip(), unit)
    except QuantityError as exc:
        fail(f"{name}: {exc}")


def out_dir(model_path: Path, out: Optional[Path]) -> Path:
    """Report folder: ``--out`` or ``reports/<model file stem>/``."""
    return out if out is not None else Path("reports") / model_path.stem


def version_callback(value: bool):
    if value:
        typer.echo(f"rotordtf {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=version_callback, is_eager=True,
                                      help="Show the version and exit.")):
    """Exact rotor dynamics by the distributed transfer function method."""


RPM = 60 / (2 * 3.141592653589793)


def _solve(call):
    """Run an analysis; a failure of the zero finder is exit 1 with its message."""
    from .analysis.nep import SearchFailed

    try:
        return call()
    except SearchFailed as exc:
        fail(f"the eigenvalue search could not be completed: {exc}", code=1)


@app.command()
def eigen(
    model_path: Path = typer.Argument(..., metavar="MODEL", help="Model file (YAML)."),
    speed: str = typer.Option("0", "--speed", "-s", help="Reference speed: rad/s or a unit string ('10000 rpm')."),
    max_freq: Optional[str] = typer.Option(None, "--max-freq", help="Search up to this frequency (rad/s or '500 Hz'). Default: enough for --modes."),
    modes: Optional[int] = typer.Option(None, "--modes", "-n", min=1, help="Report the N lowest modes (default 10 without --max-freq)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Report folder (default reports/<model stem>/)."),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="Write the mode-shape PNG."),
):
    """Eigenvalues and modes at one speed: every one in the search region, none missed."""
    from .analysis.eigen import eigen as run
    from .report import plots, tables, writers

    model = load(model_path)
    w = quantity(speed, "rad/s", "--speed")
    f = quantity(max_freq, "rad/s", "--max-freq")
    if f is not None and f <= 0:
        fail("--max-freq: expected a positive frequency")
    res = _solve(lambda: run(model, w, max_freq=f, modes=modes))
    folder = out_dir(model_path, out)
    rows = tables.eigen_rows(res)
    writers.write_csv(folder / "eigen.csv", tables.EIGEN_COLUMNS, rows)
    settings = {"speed_rad_s": w, "max_freq_rad_s": res.max_freq, "modes": modes,
                "search_region": {"imag_min_rad_s": 1e-6 * res.max_freq, "imag_max_rad_s": res.max_freq,
                                  "real_min_rad_s": -res.max_freq, "real_max_rad_s": res.max_freq}}
    results = {"rigid_body_modes": res.rigid_body_modes, "modes": rows}
    writers.write_json(folder / "eigen.json", "eigen", model, settings, results, res.warnings)
    if plot:
        plots.mode_shapes(res, folder / "eigen.png", f"{model.name}: modes at {w:.6g} rad/s")
    table = Table(title=f"{model.name}: eigenvalues at {w:.6g} rad/s ({w * RPM:.6g} rpm)")
    for col in ("mode", "Re λ (rad/s)", "Im λ (rad/s)", "f (Hz)", "ζ", "log dec", "whirl"):
        table.add_column(col, justify="right" if col != "whirl" else "left")
    for r in rows:
        table.add_row(str(r["mode"]), f"{r['real_rad_s']:.6g}", f"{r['imag_rad_s']:.10g}",
                      f"{r['freq_hz']:.8g}", f"{r['damping_ratio']:.4g}", f"{r['log_dec']:.4g}", r["whirl"])
    console.print(table)
    if res.rigid_body_modes:
        console.print(f"rigid-body modes at 0: {res.rigid_body_modes}")
    console.print(f"reports: {folder}/eigen.csv, eigen.json" + (", eigen.png" if plot else ""))


@app.command()
def critical(
    model_path: Path = typer.Argument(..., metavar="MODEL", help="Model file (YAML)."),
    max_speed: Optional[str] = typer.Option(None, "--max-speed", help="Search up to this reference speed (rad/s or '20000 rpm'). Default: the first 4."),
    sync_rotor: Optional[str] = typer.Option(None, "--sync-rotor", help="Rotor whose speed the excitation follows (default: the first)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Report folder (default reports/<model stem>/)."),
):
    """Undamped synchronous critical speeds, labelled forward/backward by the mode's whirl."""
    from .analysis.critical import critical_speeds
    from .report import tables, writers

    model = load(model_path)
    w = quantity(max_speed, "rad/s", "--max-speed")
    if w is not None and w <= 0:
        fail("--max-speed: expected a positive speed")
    names = [r.name for r in model.rotors]
    if sync_rotor is not None and sync_rotor not in names:
        fail(f"--sync-rotor: unknown rotor '{sync_rotor}' (rotors: {', '.join(names)})")
    res = _solve(lambda: critical_speeds(model, max_speed=w, sync_rotor=sync_rotor))
    folder = out_dir(model_path, out)
    rows = tables.critical_rows(res)
    writers.write_csv(folder / "critical.csv", tables.CRITICAL_COLUMNS, rows)
    note = "undamped: bearing and seal damping ignored (stiffness, including cross-coupling, kept)"
    settings = {"max_speed_rad_s": res.max_speed, "sync_rotor": res.sync_rotor,
                "rotor_ratios": {r.name: r.ratio for r in model.rotors}, "damping": "ignored"}
    writers.write_json(folder / "critical.json", "critical", model, settings,
                       {"critical_speeds": rows, "note": note}, res.warnings)
    table = Table(title=f"{model.name}: undamped critical speeds (sync rotor {res.sync_rotor})")
    for col in ("#", "Ω (rad/s)", "Ω (rpm)", "whirl"):
        table.add_column(col, justify="right" if col != "whirl" else "left")
    for r in rows:
        table.add_row(str(r["index"]), f"{r['speed_rad_s']:.8g}", f"{r['speed_rpm']:.8g}", r["whirl"])
    console.print(table)
    console.print(f"[dim]{note}; up to {res.max_speed:.6g} rad/s[/]")
    console.print(f"reports: {folder}/critical.csv, critical.json")


# -- command modules: each defines register(app) and adds its commands ------
# (one import + register line per module; keep this list sorted)
from .cli_campbell import register as _register_campbell; _register_campbell(app)  # noqa: E402,E702
from .cli_harmonic import register as _register_harmonic; _register_harmonic(app)  # noqa: E402,E702
from .cli_model import register as _register_model; _register_model(app)  # noqa: E402,E702
from .cli_sweep import register as _register_sweep; _register_sweep(app)  # noqa: E402,E702


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
