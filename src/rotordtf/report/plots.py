"""PNG figures (matplotlib, Agg backend), written atomically."""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .writers import atomic_write  # noqa: E402


def save(fig, path: Path) -> None:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    atomic_write(path, buf.getvalue())


def signed_orbit(a: np.ndarray) -> np.ndarray:
    """Orbit size ``sqrt(|u|² + |v|²)`` along a shape, signed by its phase against
    the largest point (so nodes show as sign changes); ``a`` is (points, 4)."""
    x, y = a[:, 0], a[:, 2]
    size = np.sqrt(np.abs(x) ** 2 + np.abs(y) ** 2)
    k = int(np.argmax(size))
    sign = np.sign(np.real(x * np.conj(x[k]) + y * np.conj(y[k])))
    return size * np.where(sign == 0, 1, sign)


def mode_shapes(res, path: Path, title: str, max_modes: int = 8, points: int = 41) -> None:
    """Exact mode shapes along every rotor (signed orbit size, exact inside segments)."""
    from ..analysis.eigen import shape_along

    n = min(max_modes, len(res.eigenvalues))
    if n == 0:
        return
    model = res.system.model
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.6 * n + 0.8), sharex=True, squeeze=False,
                             layout="constrained")
    for k in range(n):
        ax = axes[k, 0]
        shapes = []
        for r, rotor in enumerate(model.rotors):
            z = np.linspace(min(nd.z for nd in rotor.nodes), max(nd.z for nd in rotor.nodes),
                            points * max(1, len(rotor.segments)))
            shapes.append((rotor.name, z, shape_along(res, k, r, z)))
        top = max(np.max(np.sqrt(np.abs(a[:, 0]) ** 2 + np.abs(a[:, 2]) ** 2)) for _, _, a in shapes)
        for name, z, a in shapes:
            ax.plot(z, signed_orbit(a) / top, label=name)
        lam = res.eigenvalues[k]
        ax.set_ylabel(f"mode {k + 1}")
        ax.set_title(f"{lam.imag / (2 * np.pi):.5g} Hz, ζ = {res.damping_ratio[k]:.3g}, {res.whirl[k]}",
                     fontsize=9, loc="right")
        ax.axhline(0, color="0.7", lw=0.5)
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("z (m)")
    fig.suptitle(title + " (signed orbit size)", fontsize=10)
    save(fig, path)
