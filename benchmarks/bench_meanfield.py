"""Mean-field model: tangle vs py-pde on the same tunnelling problem, side by side in one process.

Problem: equation 1 on a sphere of radius 2.5, K = 1, D0 = 0.01, phi_s = 0.3, phi_max = 0.5; compact
seed 0.01 within r < 0.05; immobile square barrier shell sigma0 = SIGMA0, width 0.3 around r = 1.
Traversal time: first time the cluster density at r = 1.2 reaches 0.03. Reference: tangle on
N = 10000 cells with the time step Richardson-extrapolated to 0. Each tool is run over grid sizes
and solver settings; cost is the process CPU time of one solve on one numba thread (robust against
other load on the machine), excluding compilation (every configuration is run once briefly first).
Reported: for each accuracy target, the cheapest configuration of each tool reaching it, and the
ratio of CPU times. Run: ``python benchmarks/bench_meanfield.py`` (writes
benchmarks/results/meanfield.md).
"""

from __future__ import annotations

import math
import sys
import time
import warnings
from pathlib import Path

import numba
import numpy as np
import pde
from pde.trackers.base import FinishedSimulation

from tangle.meanfield import Discretisation, Model, Probe, Tunnel, integrate, step_barrier
from tangle.meanfield.study import MeanFieldStudy, traversal_grid

SIGMA0, WIDTH, RADIUS, PROBE_R, THRESHOLD, T_END = 0.45, 0.3, 2.5, 1.2, 0.03, 60.0
MODEL = Model()
TARGETS = (1e-2, 3e-3, 1e-3)


def tangle_run(n_cells: int, dt: float) -> tuple[float, float]:
    disc = Discretisation(RADIUS, n_cells, dt)
    tunnel = Tunnel()
    seed = tunnel.seed.profile(disc.grid)[None]
    barrier = step_barrier(disc, tunnel, SIGMA0, WIDTH)
    probe = Probe(0, PROBE_R, THRESHOLD, stop=True)
    integrate(MODEL, disc, seed, 0.1, static=barrier, probe=probe)  # compile / warm up
    start = time.process_time()
    sol = integrate(MODEL, disc, seed, T_END, static=barrier, probe=probe)
    return sol.crossing_time, time.process_time() - start


def pypde_run(n_cells: int, solver: str, dt: float | None, **kwargs) -> tuple[float, float, str]:
    """Crossing time, CPU time and a note; the probe is sampled every 0.02 time units and the
    crossing interpolated linearly, the run stops at the crossing."""
    grid = pde.SphericalSymGrid(radius=RADIUS, shape=n_cells)
    r = grid.axes_coords[0]
    h = RADIUS / n_cells
    lo, hi = np.clip(r - h / 2, 0, None), r + h / 2
    # the same cell averages as tangle's finite volumes
    shell = (np.clip(hi, 1 - WIDTH / 2, 1 + WIDTH / 2) ** 3
             - np.clip(lo, 1 - WIDTH / 2, 1 + WIDTH / 2) ** 3) / (hi**3 - lo**3)
    seed = (np.clip(hi, 0, 0.05) ** 3 - np.clip(lo, 0, 0.05) ** 3) / (hi**3 - lo**3)
    state = pde.ScalarField(grid, 0.01 * seed)
    barrier = pde.ScalarField(grid, SIGMA0 * shell)
    eq = pde.PDE({"c": "K*c*(1-(c+b)/phi_s) + D0*(1-(c+b)/phi_max)*laplace(c)"},
                 consts={"b": barrier, "K": MODEL.growth_rate, "D0": MODEL.diffusivity,
                         "phi_s": MODEL.phi_s, "phi_max": MODEL.phi_max},
                 bc={"derivative": 0})
    samples: list[tuple[float, float]] = []

    def probe(field, t):
        samples.append((t, float(np.interp(PROBE_R, r, field.data))))
        if not math.isfinite(samples[-1][1]):
            raise FinishedSimulation("nan")
        if samples[-1][1] >= THRESHOLD:
            raise FinishedSimulation("crossed")

    opts = {"solver": solver, "dt": dt, **kwargs}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            eq.solve(state.copy(), t_range=min(0.05, 10 * (dt or 0.01)), tracker=None, **opts)
            samples.clear()
            start = time.process_time()
            result = eq.solve(state.copy(), t_range=T_END,
                              tracker=[pde.CallbackTracker(probe, interrupts=0.02)], **opts)
            wall = time.process_time() - start
        except Exception as err:  # noqa: BLE001 (py-pde raises many kinds; report them)
            return math.nan, math.nan, f"failed: {type(err).__name__}: {str(err)[:60]}"
    values = np.array([v for _, v in samples])
    if not np.all(np.isfinite(values)) or (result is not None and
                                          not np.all(np.isfinite(result.data))):
        return math.nan, wall, "NaN in the solution"
    note = "" if values.min() >= 0 else f"negative density {values.min():.2g}"
    if values[-1] < THRESHOLD:
        return math.inf, wall, "never crossed by t = 60"
    (t0, v0), (t1, v1) = samples[-2], samples[-1]
    return t0 + (t1 - t0) * (THRESHOLD - v0) / (v1 - v0), wall, note


def main() -> int:
    numba.set_num_threads(1)
    t_a, _ = tangle_run(10000, 0.0025)
    t_b, _ = tangle_run(10000, 0.00125)
    reference = 2 * t_b - t_a
    rows = []
    for n in (250, 500, 1000, 2500):
        plain = {dt: tangle_run(n, dt) for dt in (0.08, 0.04, 0.02, 0.01, 0.005, 0.0025)}
        for dt in (0.04, 0.02, 0.01, 0.005, 0.0025):
            t, wall = plain[dt]
            rows.append(("tangle", f"N={n}, dt={dt}", t, wall, ""))
            t2, wall2 = plain[2 * dt]
            rows.append(("tangle", f"N={n}, dt={dt}, Richardson 2t(dt)-t(2dt)", 2 * t - t2,
                         wall + wall2, ""))
    pypde_configs = []
    for n in (100, 200, 400, 800):
        pypde_configs += [
            (n, "euler", None, {}, "euler adaptive (default)"),
            (n, "euler", 0.1 * (RADIUS / n) ** 2 / MODEL.diffusivity, {"adaptive": False},
             "euler, fixed dt = 0.1 h^2/D0"),
        ]
        if n <= 400:
            pypde_configs += [
                (n, "runge-kutta", None, {}, "runge-kutta adaptive"),
                (n, "implicit", 0.01, {}, "implicit (backward Euler), dt=0.01"),
                (n, "crank-nicolson", 0.01, {}, "crank-nicolson, dt=0.01"),
                (n, "scipy", None, {}, "scipy solve_ivp default (RK45)"),
            ]
        # scipy BDF builds a dense finite-difference Jacobian: 133 s at N = 200 already
        if n <= 200:
            pypde_configs.append((n, "scipy", None, {"method": "BDF"},
                                  "scipy BDF rtol 1e-3 atol 1e-6"))
        if n == 100:
            pypde_configs.append((n, "scipy", None, {"method": "BDF", "rtol": 1e-6, "atol": 1e-10},
                                  "scipy BDF rtol 1e-6 atol 1e-10"))
    for n, solver, dt, kwargs, label in pypde_configs:
        t, wall, note = pypde_run(n, solver, dt, **kwargs)
        rows.append(("py-pde", f"N={n}, {label}", t, wall, note))
        print(f"  py-pde N={n} {label}: t={t:.6g} wall={wall:.3g}s {note}", file=sys.stderr)
    lines = [
        "# Mean-field benchmark: tangle vs py-pde",
        "",
        f"Problem: sigma0 = {SIGMA0}, w = {WIDTH}, K = 1, D0 = 0.01, probe r = {PROBE_R}, "
        f"threshold {THRESHOLD}. Reference traversal time {reference:.6f} (tangle, N = 10000, "
        "Richardson dt -> 0). Cost: CPU time of one solve, one thread, compile time excluded. "
        f"numba {numba.__version__}, py-pde {pde.__version__}.",
        "",
        "| tool | configuration | traversal time | relative error | CPU time (s) | note |",
        "|---|---|---|---|---|---|",
    ]
    for tool, cfg, t, wall, note in rows:
        err = abs(t - reference) / reference if math.isfinite(t) else math.nan
        lines.append(f"| {tool} | {cfg} | {t:.6g} | {err:.2e} | {wall:.3g} | {note} |")
    lines += ["", "## Cheapest configuration reaching each accuracy", "",
              "| target relative error | tangle CPU (s) | py-pde CPU (s) | py-pde / tangle |",
              "|---|---|---|---|"]
    for target in TARGETS:
        best = {}
        for tool, cfg, t, wall, note in rows:
            err = abs(t - reference) / reference if math.isfinite(t) else math.inf
            if err <= target and not note.startswith(("failed", "NaN")) and math.isfinite(wall):
                if tool not in best or wall < best[tool][1]:
                    best[tool] = (cfg, wall)
        tg, pp = best.get("tangle"), best.get("py-pde")
        ratio = f"{pp[1] / tg[1]:.0f}x" if tg and pp else "py-pde never reached it"
        lines.append(f"| {target:g} | {tg[1]:.3g} ({tg[0]}) | "
                     f"{f'{pp[1]:.3g} ({pp[0]})' if pp else 'none'} | {ratio} |" if tg else
                     f"| {target:g} | none | - | - |")
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    study = MeanFieldStudy()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        traversal_grid(MeanFieldStudy(barrier_densities=(0.1,), barrier_widths=(0.1,)))
        start = time.perf_counter()
        grid = traversal_grid(study)
        wall = time.perf_counter() - start
    lines += ["", "## Full Figure 4b grid", "",
              f"{len(grid)} barriers ({len(study.barrier_densities)} densities x "
              f"{len(study.barrier_widths)} widths, N = {study.n_cells}, dt = "
              f"{study.dt_time_units}, t_max = {study.t_max_time_units}) on "
              f"{numba.get_num_threads()} threads: {wall:.1f} s wall; statuses "
              f"{grid['status'].value_counts().to_dict()}."]
    text = "\n".join(lines) + "\n"
    print(text)
    out = Path(__file__).parent / "results" / "meanfield.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
