"""Mean-field model: tangle vs py-pde on the same tunnelling problems, side by side in one process.

Problem (equation 1, paper parameters): sphere of radius 2.5, K = 1, D0 = 0.01, phi_s = 0.3,
phi_max = 0.5; compact seed 0.01 within r < 0.05; immobile square barrier shell of density sigma0
and width 0.3 around r = 1 (cell averages, the same input for both tools). Traversal time: first
time the cluster density at r = 1.2 (0.05 beyond the far face) reaches 0.03. Cases: sigma0 = 0.3,
0.45 (the issue's problem) and 0.49 (near phi_max). Error of a configuration: relative error of
the traversal time against the converged reference, max and mean over the cases; cost: the
summed process CPU time of the solves on one numba thread. Reference: tangle with Richardson
extrapolation in h and dt on the finest grid, checked against the next coarser reference grid.

py-pde is used as its documentation recommends for repeated solves: each solver's stepper is built
once per configuration (``solver.make_stepper``; numba compilation timed separately, since the
barrier is a compiled constant a user pays it once per barrier) and reused; the state is advanced
in chunks of CHUNK time units with the probe read after each chunk, the crossing interpolated
linearly in log(density) within the chunk (the tunnelled density grows exponentially). Every
solver is run at its largest stable (explicit) or converging (implicit fixed-point) step found by
a scan. Run: ``python benchmarks/bench_meanfield.py [--quick]`` (writes
benchmarks/results/meanfield.md).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
import warnings
from pathlib import Path

import numba
import numpy as np
import pde

from tangle.meanfield import (
    DiscretisationParams,
    ModelParams,
    ResolutionWarning,
    TunnelParams,
    traversal_table,
    traversal_times,
)

RADIUS, WIDTH, THRESHOLD, T_MAX = 2.5, 0.3, 0.03, 200.0
CASES = (0.3, 0.45, 0.49)
ISSUE_CASE = 1  # sigma0 = 0.45: the problem of the issue's ratios
MODEL = ModelParams()
TARGETS = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4)
CHUNK = 0.25
RAMP = 1.0
OLD_RATIOS = {1e-2: "2.0x", 3e-3: "4.4x", 1e-3: "2.2x", 3e-4: "5.5x", 1e-4: "-"}
FIG4B_DENSITIES = (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.47, 0.49, 0.495, 0.499)
FIG4B_WIDTHS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)


def tangle_settings(n_cells: int, dt: float, levels: int, extrapolate_h: bool, implicit_d: bool,
                    coarsen: bool = False):
    disc = DiscretisationParams(RADIUS, n_cells, dt, start_ramp_time_units=RAMP,
                                implicit_diffusivity=implicit_d)
    tunnel = TunnelParams(t_max_time_units=T_MAX, extrapolate_dt=levels > 1,
                          dt_levels=max(levels, 1), extrapolate_h=extrapolate_h, coarsen_per_case=coarsen)
    return disc, tunnel


def tangle_run(n_cells, dt, levels, extrapolate_h, implicit_d, repeats=3):
    """Traversal times of every case and the CPU time of one call per case (best of repeats)."""
    disc, tunnel = tangle_settings(n_cells, dt, levels, extrapolate_h, implicit_d)
    times, costs = [], []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResolutionWarning)
        for sigma0 in CASES:
            traversal_times(MODEL, disc, tunnel, [sigma0], [WIDTH])  # compile / warm up
            best = math.inf
            for _ in range(repeats):
                start = time.process_time()
                t = traversal_times(MODEL, disc, tunnel, [sigma0], [WIDTH]).time_units[0]
                best = min(best, time.process_time() - start)
            times.append(float(t))
            costs.append(best)
    return times, costs


def cell_average(r, h, lo_edge, hi_edge):
    lo, hi = np.clip(r - h / 2, 0, None), r + h / 2
    return (np.clip(hi, lo_edge, hi_edge) ** 3 - np.clip(lo, lo_edge, hi_edge) ** 3) / (hi**3 - lo**3)


def pypde_problem(n_cells: int, sigma0: float):
    grid = pde.SphericalSymGrid(radius=RADIUS, shape=n_cells)
    r = grid.axes_coords[0]
    h = RADIUS / n_cells
    state = pde.ScalarField(grid, 0.01 * cell_average(r, h, 0.0, 0.05))
    barrier = pde.ScalarField(grid, sigma0 * cell_average(r, h, 1 - WIDTH / 2, 1 + WIDTH / 2))
    eq = pde.PDE({"c": "K*c*(1-(c+b)/phi_s) + D0*(1-(c+b)/phi_max)*laplace(c)"},
                 consts={"b": barrier, "K": MODEL.growth_rate, "D0": MODEL.diffusivity,
                         "phi_s": MODEL.phi_s, "phi_max": MODEL.phi_max},
                 bc={"derivative": 0})
    return eq, state, r


def pypde_solve(n_cells, sigma0, make_solver, dt):
    """(crossing time, stepping CPU s, compile CPU s, note) of one case."""
    eq, state, r = pypde_problem(n_cells, sigma0)
    probe_r = 1 + WIDTH / 2 + 0.05
    j = int(np.searchsorted(r, probe_r))
    w = (probe_r - r[j - 1]) / (r[j] - r[j - 1])
    solver = make_solver(eq)
    start = time.process_time()
    stepper = solver.make_stepper(state, dt)
    stepper(state.copy(), 0.0, CHUNK)  # compiles the inner loop
    compile_s = time.process_time() - start
    field = state.copy()
    t, p_old = 0.0, 0.0
    start = time.process_time()
    while t < T_MAX:
        t_new = stepper(field, t, t + CHUNK)
        p = (1 - w) * field.data[j - 1] + w * field.data[j]
        if not math.isfinite(p):
            return math.nan, time.process_time() - start, compile_s, "NaN"
        if p >= THRESHOLD:
            cost = time.process_time() - start
            if p_old > 0:
                return t + (t_new - t) * math.log(THRESHOLD / p_old) / math.log(p / p_old), cost, \
                    compile_s, ""
            return t + (t_new - t) * (THRESHOLD - p_old) / (p - p_old), cost, compile_s, ""
        t, p_old = t_new, p
    return math.inf, time.process_time() - start, compile_s, "not crossed"


def pypde_run(n_cells, make_solver, dt):
    times, costs, compile_s, notes = [], [], 0.0, set()
    for sigma0 in CASES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                t, c, s, note = pypde_solve(n_cells, sigma0, make_solver, dt)
            except Exception as err:  # noqa: BLE001 (py-pde raises many kinds; report them)
                return None, None, math.nan, f"failed: {type(err).__name__}: {str(err)[:50]}"
        times.append(t)
        costs.append(c)
        compile_s += s
        if note:
            notes.add(note)
    return times, costs, compile_s, "; ".join(sorted(notes))


def pypde_solvers(n_cells):
    """(label, solver factory, dt) of every py-pde 0.59 solver; dt factors from the scans."""
    s = pde.solvers
    h2 = (RADIUS / n_cells) ** 2 / MODEL.diffusivity
    return [
        ("euler, fixed dt = 0.45 h^2/D0 (largest stable)", lambda eq: s.EulerSolver(eq), 0.45 * h2),
        ("euler adaptive (tolerance 1e-4, default)",
         lambda eq: s.EulerSolver(eq, adaptive=True), None),
        ("runge-kutta 4, fixed dt = 0.6 h^2/D0 (largest stable)",
         lambda eq: s.RungeKuttaSolver(eq), 0.6 * h2),
        ("runge-kutta adaptive (tolerance 1e-4)",
         lambda eq: s.RungeKuttaSolver(eq, adaptive=True), None),
        ("adams-bashforth 2, dt = 0.2 h^2/D0 (largest stable)",
         lambda eq: s.AdamsBashforthSolver(eq), 0.2 * h2),
        ("implicit (backward Euler), dt = 0.2 h^2/D0 (largest converging)",
         lambda eq: s.ImplicitSolver(eq), 0.2 * h2),
        ("crank-nicolson, dt = 0.45 h^2/D0 (largest converging)",
         lambda eq: s.CrankNicolsonSolver(eq), 0.45 * h2),
        ("scipy solve_ivp RK45 (default)", lambda eq: s.ScipySolver(eq), None),
        ("scipy solve_ivp LSODA", lambda eq: s.ScipySolver(eq, method="LSODA"), None),
    ]


def scan_rows(quick):
    """Largest stable/converging dt of the fixed-step py-pde solvers at N = 200 (sigma0 = 0.45)."""
    s = pde.solvers
    h2 = (RADIUS / 200) ** 2 / MODEL.diffusivity
    scans = {"euler": (lambda eq: s.EulerSolver(eq), (0.45, 0.5)),
             "runge-kutta": (lambda eq: s.RungeKuttaSolver(eq), (0.6, 0.7)),
             "adams-bashforth": (lambda eq: s.AdamsBashforthSolver(eq), (0.2, 0.3)),
             "implicit": (lambda eq: s.ImplicitSolver(eq), (0.2, 0.3)),
             "crank-nicolson": (lambda eq: s.CrankNicolsonSolver(eq), (0.45, 0.5))}
    if quick:  # the largest stable/converging factor and the next one up, one solver each
        scans = {k: scans[k] for k in ("euler", "runge-kutta", "implicit")}
    rows = []
    for label, (make, factors) in scans.items():
        for f in factors:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    t, _, _, note = pypde_solve(200, 0.45, make, f * h2)
                except Exception as err:  # noqa: BLE001
                    t, note = math.nan, f"{type(err).__name__}"
            rows.append((label, f, t, note))
    return rows


def errors(times, reference):
    if times is None:
        return math.nan, math.nan, math.nan
    rel = [abs(t - r) / r if math.isfinite(t) else math.inf for t, r in zip(times, reference,
                                                                            strict=True)]
    return max(rel), float(np.mean(rel)), rel[ISSUE_CASE]


def reference_times(quick):
    n_fine, n_check = (4000, 2000) if quick else (8000, 4000)
    fine, _ = tangle_run(n_fine, 0.005, 3, True, True, repeats=1)
    check, _ = tangle_run(n_check, 0.005, 3, True, True, repeats=1)
    return fine, check, n_fine, n_check


def tangle_configs(quick):
    """(n_cells, dt, dt levels, h-Richardson, implicit D)."""
    if quick:
        return [(n, dt, 3, True, imp) for n in (200, 400, 800) for dt in (0.32, 0.16, 0.08)
                for imp in (False, True) if n < 800 or dt < 0.32]
    configs = [(n, dt, 2, False, False) for n in (500, 1000, 2500) for dt in (0.04, 0.01)]
    configs += [(n, dt, lv, True, imp) for n in (100, 200, 300, 400, 600, 800, 1200)
                for dt in (0.32, 0.16, 0.08, 0.04) for lv in (2, 3) for imp in (False, True)]
    return configs


def pypde_configs(quick):
    """(n_cells, index into pypde_solvers)."""
    if quick:
        return [(n, 0) for n in (200, 400, 800)] + [(200, 2), (400, 2), (200, 6)]
    configs = [(n, 0) for n in (200, 300, 400, 600, 800, 1200, 1600, 2400, 3200, 3600)]
    configs += [(n, i) for n in (200, 400, 800, 1200) for i in (2, 6)]
    configs += [(n, i) for n in (200, 400) for i in (1, 3, 4, 5, 7, 8)]
    return configs


def fig4b(quick):
    """Fig 4b grid on two threads: wall time of each setting and its convergence, the max relative
    difference of the traversal times against a finer reference setting (and equal statuses)."""
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    settings = {  # name: (n_cells, dt, dt levels, h-Richardson, implicit D, grid per case)
        "config before issue 16": (2500, 0.01, 2, False, False, False),
        "config/config.yaml (each case on the coarsest grid resolving it)": (2000, 0.08, 3, True, True, True),
        "every case on the config's N": (2000, 0.08, 3, True, True, False),
        "coarsest common N within 0.1%": (1500, 0.08, 3, True, True, False),
        # quick: 1.5 h and 1.33 dt finer (faces still on both grids), full: 2 h, 2 dt finer
        "reference": (3000, 0.06, 3, True, True, False) if quick else (4000, 0.04, 3, True, True, False),
    }
    if quick:
        del settings["config before issue 16"]
    tables, walls = {}, {}
    for name, (n, dt, levels, xh, imp, coarsen) in settings.items():
        disc, tunnel = tangle_settings(n, dt, levels, xh, imp, coarsen)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ResolutionWarning)
            traversal_table(MODEL, DiscretisationParams(RADIUS, 100, 0.1), tunnel, [0.1], [0.1])
            start = time.perf_counter()
            tables[name] = traversal_table(MODEL, disc, tunnel, FIG4B_DENSITIES, FIG4B_WIDTHS)
            walls[name] = time.perf_counter() - start
    ref = tables["reference"]
    lines = ["| setting | N | dt | dt levels | h-Richardson | implicit D | wall (s, 2 threads) | "
             "statuses | same statuses as reference | max rel. difference | mean | worst (sigma0, w) "
             "| rejected steps |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, (n, dt, levels, xh, imp, _) in settings.items():
        a = tables[name]
        grids = sorted(a["n_cells"].unique())
        n = f"{n}" if grids == [n] else f"{'/'.join(map(str, grids))} (cases per grid: " + \
            "/".join(str(int((a["n_cells"] == g).sum())) for g in grids) + ")"
        done = (a["status"] == "traversed") & (ref["status"] == "traversed")
        rel = (np.abs(a["traversal_time_units"] - ref["traversal_time_units"])
               / ref["traversal_time_units"])[done]
        worst = a.loc[rel.idxmax()]
        lines.append(f"| {name} | {n} | {dt} | {levels} | {xh} | {imp} | {walls[name]:.1f} | "
                     f"{a['status'].value_counts().to_dict()} | "
                     f"{bool((a['status'] == ref['status']).all())} | {rel.max():.2e} | "
                     f"{rel.mean():.2e} | ({worst['barrier_density']}, {worst['barrier_width']}) | "
                     f"{int(a['n_rejected'].sum())} |")
    return lines


def table_lines(rows, reference):
    lines = ["| tool | configuration | max rel. error | mean rel. error | error sigma0=0.45 | "
             "CPU (s) | compile (s) | note |", "|---|---|---|---|---|---|---|---|"]
    for tool, cfg, times, costs, compile_s, note in rows:
        mx, mean, single = errors(times, reference)
        comp = f"{compile_s:.3g}" if compile_s is not None else "-"
        cost = sum(costs) if costs else math.nan
        lines.append(f"| {tool} | {cfg} | {mx:.2e} | {mean:.2e} | {single:.2e} | {cost:.3g} | "
                     f"{comp} | {note} |")
    return lines


def _case_costs(rows, reference, which):
    """(tool, configuration, error, CPU s) of every row that ran: the max error over the cases and
    the summed cost, or (``which`` = "single") the issue's case alone."""
    for tool, cfg, times, costs, _, _ in rows:
        if times is None:
            continue
        mx, _, single = errors(times, reference)
        yield (tool, cfg, *((single, costs[ISSUE_CASE]) if which == "single" else (mx, sum(costs))))


def cheapest(rows, reference, target, which):
    """Per tool, the cheapest configuration run whose error is at most ``target``."""
    best = {}
    for tool, cfg, err, cost in _case_costs(rows, reference, which):
        if err <= target and (tool not in best or cost < best[tool][1]):
            best[tool] = (cfg, cost)
    return best


def interpolated(rows, reference, target, which):
    """Per tool, the least cost at exactly ``target`` error: along N within each configuration
    family (a row's label without its 'N=<n>, '), log cost interpolated linearly in log error
    between the two grids that bracket the target; a family's coarsest grid that already reaches
    the target counts at its own cost (no extrapolation). Unlike :func:`cheapest`, the result does
    not depend on how close a scanned grid happens to land to the target."""
    curves = {}
    for tool, cfg, err, cost in _case_costs(rows, reference, which):
        head, _, rest = cfg.partition(", ")
        curves.setdefault((tool, rest), []).append((int(head.removeprefix("N=")), err, cost))
    best = {}
    for (tool, rest), points in curves.items():
        points.sort()
        reached = [k for k, (_, err, _) in enumerate(points) if err <= target]
        if not reached:
            continue
        k = reached[0]
        n, err, cost = points[k]
        n0, e0, c0 = points[k - 1] if k else (n, math.nan, cost)
        if k and math.isfinite(e0) and err > 0:
            f = math.log(target / e0) / math.log(err / e0)
            n, cost = n0 * (n / n0) ** f, c0 * (cost / c0) ** f
        if tool not in best or cost < best[tool][1]:
            best[tool] = (f"{rest}, N = {n:.0f}", cost)
    return best


def ratio_lines(rows, reference, which, pick=cheapest):
    lines = ["| target | tangle CPU (s) | py-pde CPU (s) | py-pde / tangle | before (issue 16) |",
             "|---|---|---|---|---|"]
    for target in TARGETS:
        best = pick(rows, reference, target, which)
        tg, pp = best.get("tangle"), best.get("py-pde")
        ratio = f"{pp[1] / tg[1]:.1f}x" if tg and pp else "-"
        old = OLD_RATIOS[target] if which == "single" else "-"
        lines.append(f"| {target:g} | {f'{tg[1]:.3g} ({tg[0]})' if tg else 'none'} | "
                     f"{f'{pp[1]:.3g} ({pp[0]})' if pp else 'not reached'} | {ratio} | {old} |")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a short run (< 5 min)")
    args = parser.parse_args()
    load_start = os.getloadavg()
    wall_start = time.perf_counter()
    numba.set_num_threads(1)
    reference, check, n_ref, n_check = reference_times(args.quick)
    rows = []
    for n, dt, lv, xh, imp in tangle_configs(args.quick):
        times, costs = tangle_run(n, dt, lv, xh, imp)
        label = (f"N={n}, dt={dt}, {lv} dt level(s){', h-Richardson' if xh else ''}"
                 f"{', implicit D' if imp else ''}")
        rows.append(("tangle", label, times, costs, None, ""))
        print(f"  tangle {label}: {errors(times, reference)} {sum(costs):.3g}s", file=sys.stderr)
    for n, i in pypde_configs(args.quick):
        label, make, dt = pypde_solvers(n)[i]
        times, costs, compile_s, note = pypde_run(n, make, dt)
        rows.append(("py-pde", f"N={n}, {label}", times, costs, compile_s, note))
        print(f"  py-pde N={n} {label}: {errors(times, reference)} {costs} {note}",
              file=sys.stderr)
    scans = scan_rows(args.quick)
    fig4b_lines = fig4b(args.quick)
    load_end = os.getloadavg()
    lines = [
        "# Mean-field benchmark: tangle vs py-pde",
        "",
        f"Mode: {'--quick' if args.quick else 'full'}; total wall time "
        f"{time.perf_counter() - wall_start:.0f} s. Load average (1, 5, 15 min) at start "
        f"{', '.join(f'{x:.2f}' for x in load_start)}, at end "
        f"{', '.join(f'{x:.2f}' for x in load_end)} ({os.cpu_count()} cores; the load average "
        f"says how busy they were). numba {numba.__version__}, "
        f"py-pde {pde.__version__}.",
        "",
        f"Problem: equation 1 with K = 1, D0 = 0.01, phi_s = 0.3, phi_max = 0.5 on a sphere of "
        f"radius {RADIUS}; seed 0.01 in r < 0.05; square barrier shell of width {WIDTH} around "
        f"r = 1 with sigma0 in {CASES}; traversal time = first time the density at r = 1.2 reaches "
        f"{THRESHOLD}. Reference traversal times {', '.join(f'{t:.6f}' for t in reference)} "
        f"(tangle, N = {n_ref}, dt = 0.005, 3 dt levels, h-Richardson); the same at N = "
        f"{n_check} differs by at most "
        f"{max(abs(a - b) / a for a, b in zip(reference, check, strict=True)):.1e} (relative). "
        f"Error: relative error of the traversal time, max and mean over the {len(CASES)} cases "
        f"and for the issue's case sigma0 = 0.45 alone. CPU: process time summed over the cases, "
        "one thread, tangle per call of `traversal_times` (best of 3), py-pde per solve with the "
        "stepper built once (compile column: building the stepper, paid once per barrier).",
        "",
        "tangle: backward-Euler Strang steps (bound-preserving) with a graded start over "
        f"{RAMP} time unit, Richardson-extrapolated in dt over the given levels (dt, 2 dt, ...) "
        "and, with h-Richardson, also in h from N and N/2 cells; 'implicit D': D taken at the end "
        "of each diffusion step (one corrector solve), which avoids the step halving near "
        "phi_max that otherwise breaks the extrapolation for sigma0 = 0.49.",
        "",
        *table_lines(rows, reference),
        "",
        "## Cheapest configuration reaching each accuracy: max error over the three cases",
        "",
        *ratio_lines(rows, reference, "max"),
        "",
        "## Cheapest configuration reaching each accuracy: the issue's case sigma0 = 0.45 alone",
        "",
        "(cost of that one case; the 'before' column gives the ratios measured in issue 16 "
        "against today's py-pde compiled once, before this change.)",
        "",
        *ratio_lines(rows, reference, "single"),
        "",
        "## Cost at exactly each accuracy, interpolated along N",
        "",
        "The tables above depend on how close a scanned grid lands to each target (a tool whose "
        "next grid just misses it pays for a much finer one). Here each configuration family's "
        "cost is interpolated to the target along N (log cost linear in log error between the "
        "two grids that bracket it; a family's coarsest grid that already reaches it at its own "
        "cost), the same rule for both tools; the cheapest family per tool.",
        "",
        "Max error over the three cases:",
        "",
        *ratio_lines(rows, reference, "max", interpolated),
        "",
        "The issue's case sigma0 = 0.45 alone:",
        "",
        *ratio_lines(rows, reference, "single", interpolated),
        "",
        "## py-pde step-size scan (N = 200, sigma0 = 0.45; dt in units of h^2/D0)",
        "",
        "| solver | dt factor | traversal time | note |",
        "|---|---|---|---|",
        *[f"| {label} | {f} | {t:.6g} | {note} |" for label, f, t, note in scans],
        "",
        "## Figure 4b grid",
        "",
        f"{len(FIG4B_DENSITIES)} densities x {len(FIG4B_WIDTHS)} widths at the paper defaults, "
        f"t_max = {T_MAX}, graded start of {RAMP} time unit in every setting. Convergence: "
        "traversal times against the reference setting (the reference row against itself).",
        "",
        *fig4b_lines,
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    out = Path(__file__).parent / "results" / "meanfield.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
