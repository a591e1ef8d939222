"""numba kernels of the radial mean-field model (equation 1) on a finite-volume grid in r.

Arrays are flat float64: ``rho`` has shape (n_fields, n_cells) and holds cell averages of the
evolving fields; ``static`` (n_cells) is the sum of immobile fields (barriers) that enter every
sum but do not evolve. ``w_lo[j]`` and ``w_hi[j]`` are A(r_{j-1/2})/(h V_j) and
A(r_{j+1/2})/(h V_j), the spherical finite-volume Laplacian weights (A = r^2 face area,
V_j = cell volume / 4 pi), with ``w_lo[0] = 0`` (regularity at r = 0) and ``w_hi[-1] = 0`` (no
flux at the outer radius).

One time step is Strang splitting: an exact logistic half step, one backward-Euler step of
D_j (Lap rho)_j with D frozen at the half-step state (an M-matrix solve, so densities stay
non-negative and every new value is a weighted mean of old ones), another exact logistic half
step. A step whose diffusion part would lift a sum above phi_max is rejected and retried with half
the step; the step is doubled again (up to the nominal one) after RECOVER_STEPS accepted steps.
"""

import numpy as np
from numba import njit, prange

STATUS_OK = 0
STATUS_STEP_UNDERFLOW = 1
BOUND_RTOL = 1e-12
RECOVER_STEPS = 16
# densities below this are set to 0 after each diffusion solve: subnormal arithmetic is ~100x slower
# and nothing below it is representable with full precision anyway
FLUSH_DENSITY = 1e-300


@njit(cache=True)
def logistic_factors(static, k, phi_s, dt, num, den, gain):
    """Per-cell factors of the exact logistic map over ``dt`` (see :func:`_logistic_factor`), with
    a = K (1 - static/phi_s): for a <= 0 num = e^{a dt}, den = 1, gain = (K/phi_s)(e^{a dt} - 1)/a;
    for a > 0 (divided through by e^{a dt}, so stiff K cannot overflow) num = 1, den = e^{-a dt},
    gain = (K/phi_s)(1 - e^{-a dt})/a. Continuous at a = 0."""
    for j in range(static.shape[0]):
        a = k * (1.0 - static[j] / phi_s)
        x = a * dt
        if x > 0.0:
            num[j] = 1.0
            den[j] = np.exp(-x)
            gain[j] = (k / phi_s) * (-np.expm1(-x) / a)
        else:
            num[j] = np.exp(x)
            den[j] = 1.0
            gain[j] = (k / phi_s) * (dt if x == 0.0 else np.expm1(x) / a)


@njit(cache=True)
def _logistic_factor(s, num, den, gain):
    """Factor by which the exact logistic map scales a cell whose evolving fields sum to ``s``.

    All evolving fields share the per-capita rate, so their sum S obeys a logistic equation with
    rate a = K (1 - static/phi_s): S(dt) = S e^{a dt} / (1 + S (K/phi_s)(e^{a dt} - 1)/a), and each
    field keeps its share of S. Scalar arguments only: helpers taking arrays are not inlined and
    would pay atomic reference counting on every cell.
    """
    return num / (den + s * gain) if s > 0.0 else 1.0


@njit(cache=True)
def _finish_factor(s, static, phi_max, num, den, gain):
    """Scale factor of the second half of a step for a cell whose diffused evolving sum is ``s``:
    the logistic half step, then a rescale of round-off excess (< BOUND_RTOL) down to phi_max."""
    f = _logistic_factor(s, num, den, gain)
    room = phi_max - static
    if s * f > room and s > 0.0:
        f = max(room, 0.0) / s
    return f


@njit(cache=True)
def strang_step(rho, backup, static, num, den, gain, d0, phi_max, dt, w_lo, w_hi, c_prime):
    """One Strang step in place, fused into two sweeps over the cells: (1) copy to ``backup``,
    logistic half step, diffusivity D_j = D0 (1 - S_j/phi_max) from the half-stepped state and
    forward elimination of the backward-Euler system (I - dt D L) x = rho; (2) back substitution,
    bound check and the second logistic half step. Returns False (state partly updated; restore
    ``backup``) when the diffused sum would exceed phi_max. Values below FLUSH_DENSITY in either
    sweep are set to 0. ``num``/``den``/``gain`` are :func:`logistic_factors` of dt/2; ``c_prime``
    is work."""
    n_fields, n_cells = rho.shape
    for j in range(n_cells):
        s = 0.0
        for i in range(n_fields):
            backup[i, j] = rho[i, j]
            s += rho[i, j]
        f = _logistic_factor(s, num[j], den[j], gain[j])
        for i in range(n_fields):
            rho[i, j] *= f
        s = static[j] + s * f
        d = d0 * (1.0 - s / phi_max)
        if d < 0.0:
            d = 0.0
        lo = -dt * d * w_lo[j]
        hi = -dt * d * w_hi[j]
        denom = 1.0 - lo - hi
        if j > 0:
            denom -= lo * c_prime[j - 1]
        inv = 1.0 / denom
        c_prime[j] = hi * inv
        for i in range(n_fields):
            x = (rho[i, j] - lo * rho[i, j - 1]) * inv if j > 0 else rho[i, j] * inv
            # the eliminated values decay geometrically ahead of a front: keep them out of the
            # (very slow) subnormal range
            rho[i, j] = x if x >= FLUSH_DENSITY else 0.0
    limit = phi_max * (1.0 + BOUND_RTOL)
    s_next = 0.0
    for j in range(n_cells - 1, -1, -1):
        s = 0.0
        for i in range(n_fields):
            x = rho[i, j] - c_prime[j] * rho[i, j + 1] if j < n_cells - 1 else rho[i, j]
            x = x if x >= FLUSH_DENSITY else 0.0
            rho[i, j] = x
            s += x
        if static[j] + s > limit:
            return False
        # the second half step goes to cell j + 1, whose diffused value the substitution no
        # longer needs; cell 0 after the loop
        if j < n_cells - 1:
            f = _finish_factor(s_next, static[j + 1], phi_max, num[j + 1], den[j + 1], gain[j + 1])
            for i in range(n_fields):
                rho[i, j + 1] *= f
        s_next = s
    f = _finish_factor(s_next, static[0], phi_max, num[0], den[0], gain[0])
    for i in range(n_fields):
        rho[i, 0] *= f
    return True


@njit(cache=True)
def _probe_value(rho, field, cell_a, cell_b, weight_b):
    return (1.0 - weight_b) * rho[field, cell_a] + weight_b * rho[field, cell_b]


@njit(cache=True)
def integrate(
    rho,
    static,
    k,
    d0,
    phi_s,
    phi_max,
    dt_nominal,
    dt_min,
    t_end,
    w_lo,
    w_hi,
    snap_times,
    snaps,
    probe,
    threshold,
    stop_at_crossing,
):
    """Integrate from t = 0 to ``t_end`` in place; returns (t_cross, t_reached, n_steps, n_rejected,
    status).

    ``snap_times`` (sorted, <= t_end) are hit exactly and the state is copied into ``snaps``
    (n_snaps, n_fields, n_cells). ``probe`` = (field, cell_a, cell_b, weight_b) as float64 defines
    the probe value (1 - w) rho[field, a] + w rho[field, b]; ``t_cross`` is the first time it
    reaches ``threshold`` (linear interpolation within the step; -1 if never). With
    ``stop_at_crossing`` the run ends at the crossing. ``status`` is STATUS_STEP_UNDERFLOW when a
    step below ``dt_min`` would still break the phi_max bound.
    """
    n_fields, n_cells = rho.shape
    c_prime = np.empty(n_cells)
    backup = np.empty_like(rho)
    num = np.empty(n_cells)
    den = np.empty(n_cells)
    gain = np.empty(n_cells)
    h_factors = -1.0
    n_ok = 0
    field = int(probe[0])
    cell_a = int(probe[1])
    cell_b = int(probe[2])
    weight_b = probe[3]
    t = 0.0
    dt = dt_nominal
    n_steps = 0
    n_rejected = 0
    t_cross = -1.0
    i_snap = 0
    n_snaps = snap_times.shape[0]
    while i_snap < n_snaps and snap_times[i_snap] <= 0.0:
        snaps[i_snap] = rho
        i_snap += 1
    p_old = _probe_value(rho, field, cell_a, cell_b, weight_b)
    if p_old >= threshold:
        t_cross = 0.0
        if stop_at_crossing:
            return t_cross, t, n_steps, n_rejected, STATUS_OK
    while t < t_end:
        h = dt
        t_target = t + h
        if t_end - t <= h:
            h = t_end - t
            t_target = t_end
        if i_snap < n_snaps and snap_times[i_snap] - t <= h:
            h = snap_times[i_snap] - t
            t_target = snap_times[i_snap]
        if h != h_factors:
            logistic_factors(static, k, phi_s, 0.5 * h, num, den, gain)
            h_factors = h
        if not strang_step(rho, backup, static, num, den, gain, d0, phi_max, h, w_lo, w_hi,
                           c_prime):
            rho[:, :] = backup
            n_rejected += 1
            n_ok = 0
            dt = 0.5 * h
            if dt < dt_min:
                return t_cross, t, n_steps, n_rejected, STATUS_STEP_UNDERFLOW
            continue
        t_new = t_target
        n_steps += 1
        # after a rejection, try a doubled step only once RECOVER_STEPS steps in a row succeeded
        n_ok += 1
        if dt < dt_nominal and n_ok >= RECOVER_STEPS:
            dt = min(dt_nominal, 2.0 * dt)
            n_ok = 0
        p_new = _probe_value(rho, field, cell_a, cell_b, weight_b)
        if t_cross < 0.0 and p_new >= threshold:
            t_cross = t + h * (threshold - p_old) / (p_new - p_old)
            if stop_at_crossing:
                return t_cross, t_new, n_steps, n_rejected, STATUS_OK
        p_old = p_new
        t = t_new
        while i_snap < n_snaps and snap_times[i_snap] <= t:
            snaps[i_snap] = rho
            i_snap += 1
    return t_cross, t, n_steps, n_rejected, STATUS_OK


@njit(cache=True, parallel=True)
def integrate_many(
    rho0,
    statics,
    k,
    d0,
    phi_s,
    phi_max,
    dt_nominal,
    dt_min,
    t_end,
    w_lo,
    w_hi,
    probes,
    thresholds,
    out,
):
    """Run independent single-field cases in parallel, stopping each at its probe crossing.

    ``rho0`` (n_cases, n_cells) initial densities, ``statics`` (n_cases, n_cells) barriers,
    ``probes`` (n_cases, 4), ``thresholds`` (n_cases). ``out`` (n_cases, 6) receives t_cross,
    t_reached, n_steps, n_rejected, status and the probe value at the end.
    """
    n_cases, n_cells = rho0.shape
    no_snaps = np.empty(0)
    for c in prange(n_cases):
        rho = np.empty((1, n_cells))
        rho[0, :] = rho0[c]
        snaps = np.empty((0, 1, n_cells))
        t_cross, t_reached, n_steps, n_rejected, status = integrate(
            rho,
            statics[c],
            k,
            d0,
            phi_s,
            phi_max,
            dt_nominal,
            dt_min,
            t_end,
            w_lo,
            w_hi,
            no_snaps,
            snaps,
            probes[c],
            thresholds[c],
            True,
        )
        out[c, 0] = t_cross
        out[c, 1] = t_reached
        out[c, 2] = n_steps
        out[c, 3] = n_rejected
        out[c, 4] = status
        out[c, 5] = _probe_value(rho, 0, int(probes[c, 1]), int(probes[c, 2]), probes[c, 3])
