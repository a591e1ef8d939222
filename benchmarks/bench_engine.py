"""Fair benchmark of the rigid-body engine against manifold3d (overlap volume) and python-fcl
(yes/no collision), side by side in one process, on two synthetic 20-cell branches in contact.

Run: ``python benchmarks/bench_engine.py [--quick]``; prints tables and writes
benchmarks/results/engine.md. Fairness rules: every error is against the exact overlap of the
ellipsoids (line integral, 0.01 um lines); manifold3d gets volume-matched meshes (each cell's
sphere mesh scaled to the sphere's volume) at increasing resolution until its max error matches
tangle's default (measured, not extrapolated); one table feeds both the same mesh, another each
its best input (tangle the ellipsoids, manifold3d the meshes); setup is timed beside queries with
the break-even count; fcl runs with plain numpy poses on a walk that stays near contact. Times are
CPU seconds of this process (time.process_time, summed over threads) unless marked wall; the load
average is recorded at the start and end of every section.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import fcl
import manifold3d as m3
import numpy as np
import trimesh

from tangle.geometry import Body, Pose, StaticField, overlap_volume
from tangle.geometry import kernels_collision as kc
from tangle.geometry import kernels_field as kf
from tangle.geometry.accuracy import contact_pair
from tangle.geometry.branches import BranchShape, posed_cells, synthetic_branch
from tangle.geometry.directions import uniform_unit
from tangle.geometry.exact import ellipsoid_union_overlap_volume
from tangle.geometry.pose import random_translations
from tangle.geometry.queries import collides, collision_arguments, overlap_arguments
from tangle.motion import DragParams, Scene, drag
from tangle.rng import generator

SEED = 1
OUT = Path(__file__).parent / "results" / "engine.md"
DRAG_QUERIES = 1000 * 44  # a Figure 2c drag run: 1000 directions x 44 steps


def load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def cpu(fn, n=1):
    """CPU seconds per call of fn (after one warm-up call) and its last value."""
    v = fn()
    t0 = time.process_time()
    for _ in range(n):
        v = fn()
    return (time.process_time() - t0) / n, v


def volume_matched_sphere(segments: int) -> m3.Manifold:
    unit = m3.Manifold.sphere(1.0, segments)
    return unit.scale([(4.0 / 3.0 * np.pi / unit.volume()) ** (1.0 / 3.0)] * 3)


def branch_manifold(cells, segments: int) -> m3.Manifold:
    """Union of the cells' volume-matched sphere meshes, each scaled and turned into its cell."""
    sphere = volume_matched_sphere(segments)
    parts = []
    for c, a, r in zip(*cells, strict=True):
        t = np.zeros((3, 4))
        t[:, :3] = r * a  # columns: the cell's axes times its semi-axes
        t[:, 3] = c
        parts.append(sphere.transform(t.tolist()))
    return m3.Manifold.batch_boolean(parts, m3.OpType.Add)


def posed_manifold(man: m3.Manifold, rot, t) -> m3.Manifold:
    tr = np.zeros((3, 4))
    tr[:, :3] = rot
    tr[:, 3] = t
    return man.transform(tr.tolist())


def as_trimesh(man: m3.Manifold) -> trimesh.Trimesh:
    mesh = man.to_mesh()
    return trimesh.Trimesh(np.asarray(mesh.vert_properties[:, :3], float),
                           np.asarray(mesh.tri_verts, np.int64), process=True)


def pose_classes(a, b, t_overlap, n, rng):
    """'aligned': pure translations (the drag case); 'random': the pair turned by a random
    rotation (A turned in its frame, B by the same rotation): (rotation of A, pose of B, exact)."""
    out = {}
    shifts = random_translations(rng, n, 0.4)
    aligned = [(np.eye(3), Pose(translation=t_overlap + s)) for s in shifts]
    turns = [Pose(uniform_unit(rng, 4)) for _ in range(n)]
    rand = [(r.matrix, r.compose(Pose(translation=t_overlap))) for r in turns]
    for name, poses in (("aligned", aligned), ("random", rand)):
        out[name] = [(ra, p, ellipsoid_union_overlap_volume(
            posed_cells(a, ra, np.zeros(3)), posed_cells(b, p.matrix, p.translation), 0.01))
            for ra, p in poses]
    return out


def tangle_overlap(a_body_for, b_body, cases):
    """(max |rel error|, mean |rel error|, CPU s per query) of the default estimator."""
    errs, times = [], []
    fields = {}
    for ra, p, exact in cases:
        key = ra.tobytes()
        if key not in fields:
            fields[key] = StaticField.from_bodies([a_body_for(ra)])
        dt, v = cpu(lambda p=p, f=fields[key]: overlap_volume(b_body, f, p), 20)
        errs.append(abs(v / exact - 1))
        times.append(dt)
    return max(errs), float(np.mean(errs)), float(np.mean(times))


def manifold_overlap(man_a, man_b, cases):
    errs, times = [], []
    for ra, p, exact in cases:
        ma = posed_manifold(man_a, ra, np.zeros(3))
        mb = posed_manifold(man_b, p.matrix, p.translation)
        dt, v = cpu(lambda ma=ma, mb=mb: (ma ^ mb).volume(), 2)
        errs.append(abs(v / exact - 1))
        times.append(dt)
    return max(errs), float(np.mean(errs)), float(np.mean(times))


def overlap_section(out, a, b, t_overlap, quick):
    rng = generator(SEED, "bench-engine", "poses")
    cases = pose_classes(a, b, t_overlap, 6 if quick else 12, rng)
    out(f"## Overlap volume (load {load()})")
    out()
    out("Exact overlaps (line integral): aligned "
        f"{min(c[2] for c in cases['aligned']):.1f}-{max(c[2] for c in cases['aligned']):.1f} "
        f"um^3, random {min(c[2] for c in cases['random']):.1f}-"
        f"{max(c[2] for c in cases['random']):.1f} um^3; {len(cases['aligned'])} poses each.")
    out()
    tangle_rows = best_input_tangle(out, a, b, cases, quick)
    man_rows = best_input_manifold(out, a, b, cases, quick, tangle_rows)
    same_input(out, a, b, cases, quick)
    return tangle_rows, man_rows


def best_input_tangle(out, a, b, cases, quick):
    out("### Best input: tangle on the ellipsoids (default estimator, sharpened offset-adaptive)")
    out()
    out("| h (um) | setup CPU s (both bodies, field) | aligned max / mean err | random max / mean "
        "err | CPU us/query (aligned) |")
    out("| --- | --- | --- | --- | --- |")
    rows = {}
    for h in ((0.4, 0.2) if quick else (0.4, 0.3, 0.2)):
        t0 = time.process_time()
        body_b = Body.from_ellipsoids(*b[:2], h, rotations=b[2])
        body_a = Body.from_ellipsoids(*a[:2], h, rotations=a[2])
        f = StaticField.from_bodies([body_a])
        overlap_arguments(body_b, f)
        setup = time.process_time() - t0

        def a_for(ra, h=h, body_a=body_a):
            if np.allclose(ra, np.eye(3)):
                return body_a
            c = posed_cells(a, ra, np.zeros(3))
            return Body.from_ellipsoids(*c[:2], h, rotations=c[2])

        al = tangle_overlap(a_for, body_b, cases["aligned"])
        rd = tangle_overlap(a_for, body_b, cases["random"])
        rows[h] = dict(setup=setup, aligned=al, random=rd)
        out(f"| {h} | {setup:.2f} | {al[0]:.4f} / {al[1]:.4f} | {rd[0]:.4f} / {rd[1]:.4f} | "
            f"{al[2] * 1e6:.0f} |")
    out()
    return rows


def best_input_manifold(out, a, b, cases, quick, tangle_rows):
    target = max(tangle_rows[0.2]["aligned"][0], tangle_rows[0.2]["random"][0])
    out(f"### Best input: manifold3d on volume-matched meshes, refined until its max error is at "
        f"most tangle's at h = 0.2 um ({target:.4f})")
    out()
    out("| segments | triangles (A + B) | setup CPU s | aligned max / mean err | random max / "
        "mean err | CPU us/query |")
    out("| --- | --- | --- | --- | --- | --- |")
    rows = {}
    for seg in ((24, 48, 96, 144) if quick else (24, 48, 96, 144, 192)):
        t0 = time.process_time()
        ma, mb = branch_manifold(a, seg), branch_manifold(b, seg)
        setup = time.process_time() - t0
        al = manifold_overlap(ma, mb, cases["aligned"])
        rd = manifold_overlap(ma, mb, cases["random"])
        rows[seg] = dict(setup=setup, aligned=al, random=rd, tris=ma.num_tri() + mb.num_tri())
        out(f"| {seg} | {rows[seg]['tris']} | {setup:.2f} | {al[0]:.4f} / {al[1]:.4f} | "
            f"{rd[0]:.4f} / {rd[1]:.4f} | {al[2] * 1e6:.0f} |")
        if max(al[0], rd[0]) <= target:
            break
    out()
    return rows


def same_input(out, a, b, cases, quick):
    out("### Same input: both fed the same volume-matched mesh (96 segments per cell)")
    out()
    ma, mb = branch_manifold(a, 96), branch_manifold(b, 96)
    ta, tb = as_trimesh(ma), as_trimesh(mb)
    out("| method | setup CPU s | aligned max / mean err | CPU us/query |")
    out("| --- | --- | --- | --- |")
    man = manifold_overlap(ma, mb, cases["aligned"])
    out(f"| manifold3d boolean | 0 (mesh given) | {man[0]:.4f} / {man[1]:.4f} | "
        f"{man[2] * 1e6:.0f} |")
    for h in ((0.2,) if quick else (0.3, 0.2)):
        t0 = time.process_time()
        body_a, body_b = Body.from_mesh(ta, h), Body.from_mesh(tb, h)
        f = StaticField.from_bodies([body_a])
        overlap_arguments(body_b, f)
        setup = time.process_time() - t0
        res = tangle_overlap(lambda ra, body_a=body_a: body_a, body_b, cases["aligned"])
        out(f"| tangle from the mesh, h = {h} um | {setup:.2f} | {res[0]:.4f} / {res[1]:.4f} | "
            f"{res[2] * 1e6:.0f} |")
    out()
    out("(Errors against the exact ellipsoids: both carry the mesh's own deviation from them.)")
    out()


def manifold_drag_cpu(a, b, start, seg, n_sample):
    """manifold3d's CPU seconds per query on the poses of a drag run: ``n_sample`` of the 1000
    Fibonacci directions (evenly picked) x all 44 steps, at ``seg`` segments."""
    from tangle.geometry.directions import fibonacci_directions

    dirs = fibonacci_directions(1000)[:: 1000 // n_sample][:n_sample]
    ma, mb = branch_manifold(a, seg), branch_manifold(b, seg)
    dist = DragParams(step=0.384, max_distance=16.64).distances
    t0 = time.process_time()
    for d in dirs:
        for s in dist:
            (ma ^ mb.translate(tuple(start + s * d))).volume()
    return (time.process_time() - t0) / (len(dirs) * len(dist))


def drag_section(out, a, b, t_contact, u, tangle_rows, man_rows, quick):
    """A Figure 2c drag run, setup included: the tangle run measured (wall and CPU) against
    manifold3d at matched max error, its CPU per query measured on a sample of the same run's
    poses, times the run's query count, plus its setup."""
    out(f"## Figure 2c drag run, setup included (load {load()})")
    out()
    h = 0.2
    n_dir = 100 if quick else 1000
    start = t_contact - 0.5 * u
    w0, c0 = time.perf_counter(), time.process_time()
    body_a = Body.from_ellipsoids(*a[:2], h, rotations=a[2])
    body_b = Body.from_ellipsoids(*b[:2], h, rotations=b[2]).with_pose(Pose(translation=start))
    res = drag(Scene("bench-drag", (body_b, body_a), {"drag"}),
               DragParams(n_directions=n_dir, step=0.384, max_distance=16.64))
    wall, cpu_s = time.perf_counter() - w0, time.process_time() - c0
    per_run = cpu_s * DRAG_QUERIES / (n_dir * len(res.distances))
    seg = max(man_rows)
    m = man_rows[seg]
    n_sample = 3 if quick else 10
    man_query = manifold_drag_cpu(a, b, start, seg, n_sample)
    man_run = m["setup"] + DRAG_QUERIES * man_query
    out("| method | error (max, aligned poses) | CPU s for 1000 x 44 queries incl. setup | "
        "ratio |")
    out("| --- | --- | --- | --- |")
    out(f"| manifold3d, {seg} segments ({m['tris']} triangles) | {m['aligned'][0]:.4f} | "
        f"{man_run:.0f} ({man_query * 1e3:.1f} ms per query on {n_sample} x 44 of the run's "
        "poses, x 44000, + setup) | 1x |")
    out(f"| tangle, h = {h} um, threaded drag kernel | {tangle_rows[h]['aligned'][0]:.4f} | "
        f"{per_run:.1f} (run of {n_dir} directions: wall {wall:.1f} s, CPU {cpu_s:.1f} s, "
        f"setup included) | {man_run / per_run:.0f}x |")
    out()
    per_query = tangle_rows[h]["aligned"][2]
    br = (tangle_rows[h]["setup"] - m["setup"]) / max(m["aligned"][2] - per_query, 1e-12)
    out(f"Break-even: tangle's extra setup ({tangle_rows[h]['setup']:.2f} s vs "
        f"{m['setup']:.2f} s CPU) is repaid after {max(br, 0):.1f} queries.")
    out()


def fcl_object(man: m3.Manifold):
    mesh = man.to_mesh()
    bvh = fcl.BVHModel()
    v = np.asarray(mesh.vert_properties[:, :3], dtype=np.float64)
    f = np.asarray(mesh.tri_verts, dtype=np.int32)
    bvh.beginModel(len(v), len(f))
    bvh.addSubModel(v, f)
    bvh.endModel()
    return fcl.CollisionObject(bvh, fcl.Transform())


def quat_mul(p, q):
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def quat_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def near_contact_walk(test, start_t, com_body, target, n, rng):
    """A walk that stays near contact: moves of 0.1 um and 0.5 degrees about the centre of mass
    (numpy pose maths), rejected when ``test(rot, t)`` says collision; a free move away from the
    other body's centre is accepted only with probability exp(-d / 0.02 um). Returns the proposed
    poses (rots, ts) and the verdicts."""
    q, t = np.array([1.0, 0, 0, 0]), start_t.copy()
    rots, ts, hits = [], [], []
    for _ in range(n):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        step = rng.normal(size=3)
        step *= 0.1 / np.linalg.norm(step)
        dq = np.r_[np.cos(np.deg2rad(0.25)), np.sin(np.deg2rad(0.25)) * axis]
        c = quat_matrix(q) @ com_body + t
        q_new = quat_mul(dq, q)
        rot = quat_matrix(q_new)
        t_new = c - rot @ com_body + step
        hit = test(rot, t_new)
        rots.append(rot)
        ts.append(t_new)
        hits.append(hit)
        if not hit:
            d = np.linalg.norm(c + step - target) - np.linalg.norm(c - target)
            if d <= 0 or rng.random() < np.exp(-d / 0.02):
                q, t = q_new, t_new
    return np.array(rots), np.array(ts), np.array(hits)


def collision_section(out, a, b, t_contact, u, quick):
    out(f"## Yes/no collision on a walk near contact (load {load()})")
    out()
    h = 0.4
    body_a = Body.from_ellipsoids(*a[:2], h, rotations=a[2])
    body_b = Body.from_ellipsoids(*b[:2], h, rotations=b[2])
    f = StaticField.from_bodies([body_a])
    t0 = time.process_time()
    coll = collision_arguments(body_b, f)
    setup = time.process_time() - t0
    oa, ob = fcl_object(branch_manifold(a, 48)), fcl_object(branch_manifold(b, 48))
    req = fcl.CollisionRequest()

    def fcl_test(rot, t):
        ob.setTransform(fcl.Transform(rot, t))
        return fcl.collide(oa, ob, req, fcl.CollisionResult()) > 0

    n = 1000 if quick else 3000
    rng = generator(SEED, "bench-engine", "walk")
    com = body_b.centre_of_mass
    t0 = time.process_time()
    rots, ts, fh = near_contact_walk(fcl_test, t_contact + 0.3 * u, com,
                                     body_a.centre_of_mass_world, n, rng)
    fcl_step = (time.process_time() - t0) / n
    t0 = time.process_time()
    for i in range(n):
        fcl_test(rots[i], ts[i])
    fcl_test_only = (time.process_time() - t0) / n
    th = kc.collides_many(rots[:5], ts[:5], coll)
    coll.samples.witness[0] = -1
    t0 = time.process_time()
    th = np.array([kc.collides(rots[i], ts[i], coll) for i in range(n)])
    tangle_test = (time.process_time() - t0) / n
    shuffled = rng.permutation(n)  # the same poses out of order: the witness of the last hit helps less
    coll.samples.witness[0] = -1
    t0 = time.process_time()
    for i in shuffled:
        kc.collides(rots[i], ts[i], coll)
    tangle_shuffled = (time.process_time() - t0) / n
    far = ts[0] + 1e4  # a pose far from the static body: the call's floor (dispatch, the cull)
    t0 = time.process_time()
    for _ in range(n):
        kc.collides(rots[0], far, coll)
    tangle_floor = (time.process_time() - t0) / n
    out(f"{n} proposed poses of fcl's walk (python-fcl, OBBRSS BVH of the 48-segment meshes, "
        f"numpy pose maths); fcl finds {int(fh.sum())} collisions. tangle at h = {h} um (bound "
        f"{0.5 * h} um), surface index built in {setup:.2f} CPU s.")
    out()
    out("| method | collisions | missed (fcl yes, tangle no) | CPU us per test | CPU us per "
        "walk step | speed-up (test) |")
    out("| --- | --- | --- | --- | --- | --- |")
    out(f"| python-fcl | {int(fh.sum())} | - | {fcl_test_only * 1e6:.1f} | {fcl_step * 1e6:.1f} "
        "| 1x |")
    out(f"| tangle exact narrow phase | {int(th.sum())} | {int(np.sum(fh & ~th))} | "
        f"{tangle_test * 1e6:.1f} | - | {fcl_test_only / tangle_test:.2f}x |")
    out(f"| tangle, the same poses shuffled | {int(th.sum())} | {int(np.sum(fh & ~th))} | "
        f"{tangle_shuffled * 1e6:.1f} | - | {fcl_test_only / tangle_shuffled:.2f}x |")
    out()
    out("tangle's extra collisions are poses whose gap is below its stated bound of half a voxel; "
        "the accuracy study (results/accuracy/engine.csv) measures the widest one. tangle tries the "
        "sample that hit in the last colliding pose first (its witness); in the walk's order that "
        "settles most collisions at once, shuffled the poses lose that coherence. Each call from "
        f"Python pays numba's dispatch of the bundle's arrays: a pose far from the static body costs "
        f"{tangle_floor * 1e6:.1f} us.")
    out()
    return fcl_test_only / tangle_test


def setup_section(out, quick):
    out(f"## Setup of a branch pair at h = 0.2 um (load {load()})")
    out()
    out("| cells per branch | wall s | CPU s (both threads) | stored bricks (static field) |")
    out("| --- | --- | --- | --- |")
    for n_cells in ((20,) if quick else (20, 80)):
        shape = BranchShape(n_cells=n_cells)
        cells = [synthetic_branch(shape, generator(SEED, "bench-setup", n_cells, k))
                 for k in range(2)]
        w0, c0 = time.perf_counter(), time.process_time()
        a = Body.from_ellipsoids(*cells[0][:2], 0.2, rotations=cells[0][2])
        b = Body.from_ellipsoids(*cells[1][:2], 0.2, rotations=cells[1][2])
        f = StaticField.from_bodies([a])
        ov = overlap_arguments(b, f)
        out(f"| {n_cells} | {time.perf_counter() - w0:.2f} | {time.process_time() - c0:.2f} | "
            f"{len(ov.field.nodes)} |")
    out()


def warm_up(a, b, t_overlap):
    """Compile every kernel a timed section calls (the ellipsoid and the mesh routes), so no
    section's CPU time holds numba's compilation."""
    Body.from_mesh(trimesh.creation.icosphere(subdivisions=2, radius=3.0), 1.0)
    small = Body.from_ellipsoids(*a[:2], 1.0, rotations=a[2])
    f = StaticField.from_bodies([small])
    other = Body.from_ellipsoids(*b[:2], 1.0, rotations=b[2])
    overlap_volume(other, f, Pose(translation=t_overlap))
    collides(other, f, Pose(translation=t_overlap))
    kf.overlap_volumes(np.eye(3)[None], t_overlap[None], overlap_arguments(other, f))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer poses and directions (< 5 min)")
    args = ap.parse_args()
    lines = []

    def out(s=""):
        print(s)
        sys.stdout.flush()
        lines.append(s)

    start = load()
    a, b, t_overlap, u, t_contact = contact_pair(20, SEED, 60.0)
    warm_up(a, b, t_overlap)
    out("# Rigid-body engine benchmark (synthetic 20-cell branches, cells 12.8 x 6.4 um)")
    out()
    out(f"Mode: {'quick' if args.quick else 'full'}; machine: {os.cpu_count()} cores; load average "
        f"(1/5/15 min) at start {start} (each section gives its own).")
    out()
    tangle_rows, man_rows = overlap_section(out, a, b, t_overlap, args.quick)
    drag_section(out, a, b, t_contact, u, tangle_rows, man_rows, args.quick)
    collision_section(out, a, b, t_contact, u, args.quick)
    setup_section(out, args.quick)
    out(f"Load average at the end: {load()}.")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
