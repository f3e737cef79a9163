"""Rows of the report tables (conventions.md "Minimum CSV columns"), plain dicts."""

from __future__ import annotations

import numpy as np

RPM = 60 / (2 * np.pi)

EIGEN_COLUMNS = ["mode", "real_rad_s", "imag_rad_s", "freq_hz", "freq_rpm", "damping_ratio",
                 "log_dec", "whirl", "whirl_indicator"]
CRITICAL_COLUMNS = ["index", "speed_rad_s", "speed_rpm", "whirl", "whirl_indicator"]


def eigen_rows(res) -> list[dict]:
    rows = []
    for k, lam in enumerate(res.eigenvalues):
        rows.append({
            "mode": k + 1, "real_rad_s": lam.real, "imag_rad_s": lam.imag,
            "freq_hz": res.freq_hz[k], "freq_rpm": lam.imag * RPM,
            "damping_ratio": res.damping_ratio[k], "log_dec": res.log_dec[k],
            "whirl": res.whirl[k], "whirl_indicator": res.whirl_indicator[k],
        })
    return rows


def critical_rows(res) -> list[dict]:
    return [{"index": k + 1, "speed_rad_s": w, "speed_rpm": w * RPM, "whirl": res.whirl[k],
             "whirl_indicator": res.whirl_indicator[k]} for k, w in enumerate(res.speeds)]
