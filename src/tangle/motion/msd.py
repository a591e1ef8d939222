"""Mean-squared displacement over all lags and the effective diffusion constant.

Convention: ``MSD(tau) = <|x(t + tau) - x(t)|^2>`` in 3-D, averaged over all start times t of a
trajectory and then over replicates; ``D_eff`` is the slope of MSD versus tau (no factor 6), so a
free walk with steps of fixed length a has ``D_eff = a^2`` per step (the paper's
``D0 = (0.4 um / 12.8 um)^2 = 9.77e-4`` cell lengths squared per step). Fit: for each replicate a
least-squares line through the origin of its time-averaged MSD over lags 1..tau_fit; ``D_eff`` is
the mean of the replicate slopes and its error the standard error of that mean.
"""

from __future__ import annotations

import numpy as np


def msd_all_lags(trajectory) -> np.ndarray:
    """Time-averaged MSD of one trajectory ((n + 1, 3)) for lags 0..n (FFT, O(n log n))."""
    x = np.asarray(trajectory, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != 3 or len(x) < 1:
        raise ValueError(f"trajectory must have shape (n + 1, 3), got {x.shape}")
    n = len(x)
    d = np.sum(x * x, axis=1)
    q = 2.0 * d.sum()
    s1 = np.empty(n)
    for m in range(n):
        s1[m] = q / (n - m)
        q -= d[m] + d[n - 1 - m]
    f = np.fft.rfft(x, n=2 * n, axis=0)
    ac = np.fft.irfft(f * f.conj(), n=2 * n, axis=0)[:n].sum(axis=1)
    s2 = ac / (n - np.arange(n))
    return np.maximum(s1[:n] - 2.0 * s2, 0.0) if n > 1 else np.zeros(1)


def fit_slope(msd: np.ndarray, tau_fit: int) -> float:
    """Least-squares slope through the origin of msd[1..tau_fit] against lag."""
    if int(tau_fit) != tau_fit or tau_fit < 1 or tau_fit >= len(msd):
        raise ValueError(f"tau_fit must be an integer in [1, {len(msd) - 1}], got {tau_fit!r}")
    tau = np.arange(1, tau_fit + 1, dtype=np.float64)
    return float(np.dot(tau, msd[1:tau_fit + 1]) / np.dot(tau, tau))
