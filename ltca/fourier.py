"""Periodic fit of a quantity sampled over one mesh period: polynomial, then Fourier series.

The samples are joined by a periodic cubic spline (piecewise polynomial, C2 across the
period boundary); its Fourier coefficients, truncated to H harmonics, give the periodic
function dynamics uses. H never exceeds what N samples resolve: (N - 1) // 2 (above
that the sine and cosine of a harmonic cannot both be determined from the samples).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from asymgear.geometry.errors import InputError

#: Spline evaluation points per sample for the Fourier coefficients.
OVERSAMPLE = 64


@dataclass(frozen=True)
class PeriodicFit:
    """f(tau) = mean + sum_h cos[h-1] cos(2 pi h tau) + sin[h-1] sin(2 pi h tau), tau in mesh periods.

    mean : float (unit of the fitted quantity)
    cos, sin : (H,) float, same unit
    """

    mean: float
    cos: np.ndarray
    sin: np.ndarray

    @property
    def harmonics(self) -> int:
        return int(np.asarray(self.cos).size)

    def __call__(self, tau: np.ndarray | float) -> np.ndarray:
        tau = np.asarray(tau, dtype=float)
        h = np.arange(1, self.harmonics + 1)
        phase = 2.0 * np.pi * tau[..., None] * h
        return self.mean + (np.cos(phase) @ np.asarray(self.cos) + np.sin(phase) @ np.asarray(self.sin))

    def to_arrays(self, prefix: str) -> dict[str, np.ndarray]:
        return {f"{prefix}_mean": np.asarray(self.mean), f"{prefix}_cos": np.asarray(self.cos), f"{prefix}_sin": np.asarray(self.sin)}

    @classmethod
    def from_arrays(cls, d: dict[str, np.ndarray], prefix: str) -> "PeriodicFit":
        return cls(float(d[f"{prefix}_mean"]), np.asarray(d[f"{prefix}_cos"], float), np.asarray(d[f"{prefix}_sin"], float))


def supported_harmonics(samples: int) -> int:
    """Most harmonics ``samples`` equally spaced samples determine: (N - 1) // 2."""
    return max(0, (samples - 1) // 2)


def fit_periodic(tau: np.ndarray, values: np.ndarray, harmonics: int) -> PeriodicFit:
    """Fit samples ``values`` at phases ``tau`` (sorted, distinct, in [0, 1)).

    harmonics : wanted H; the fit uses min(H, supported_harmonics(N))
    """
    tau = np.asarray(tau, dtype=float)
    values = np.asarray(values, dtype=float)
    if tau.size < 1 or tau.shape != values.shape or np.any(np.diff(tau) <= 0) or tau[0] < 0 or tau[-1] >= 1:
        raise InputError("ltca.positions", "need sorted distinct phases in [0, 1) with one value each")
    if harmonics < 0:
        raise InputError("ltca.harmonics", f"must be >= 0, got {harmonics}")
    h = min(harmonics, supported_harmonics(tau.size))
    if tau.size < 3:
        return PeriodicFit(float(values.mean()), np.zeros(h), np.zeros(h))
    spline = CubicSpline(np.append(tau, tau[0] + 1.0), np.append(values, values[0]), bc_type="periodic")
    m = OVERSAMPLE * tau.size
    grid = tau[0] + np.arange(m) / m
    coeffs = np.fft.rfft(spline(grid)) / m
    shift = np.exp(-2j * np.pi * np.arange(coeffs.size) * tau[0])  # grid starts at tau[0]
    coeffs = coeffs * shift
    return PeriodicFit(float(coeffs[0].real), 2.0 * coeffs[1 : h + 1].real, -2.0 * coeffs[1 : h + 1].imag)


def fit_error(fit: PeriodicFit, tau: np.ndarray, values: np.ndarray) -> dict[str, float]:
    """Error of ``fit`` against samples ``values`` at phases ``tau`` (e.g. a denser LTCA),
    relative to the samples' mean: {"max_rel", "rms_rel", "mean_rel"} (dimensionless)."""
    values = np.asarray(values, dtype=float)
    diff = fit(np.asarray(tau, dtype=float)) - values
    mean = float(values.mean())
    return {
        "max_rel": float(np.abs(diff).max() / mean),
        "rms_rel": float(np.sqrt(np.mean(diff**2)) / mean),
        "mean_rel": float((fit.mean - mean) / mean),
    }
