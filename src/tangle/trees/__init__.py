"""Branched-tree growth ensembles (Figure 3, S3, S4). Lengths in simulation units (1 step = 1).

API summary:

``growth``
    ``GrowthParams(branch_length_diameters=Lambda, branching_angle_deg=theta, n_branchings=B,
    diameter_units=d, disk_points, retreat_units, rule, max_tips)``; ``grow_tree(params, seed_xyz,
    rng_seed, obstacle=None) -> Tree`` (numba kernel); ``Tree.centreline``, ``.directions``,
    ``.generation``, ``.points()`` (disks), ``.centre_of_mass()``, ``.r_max()``, ``.diameter()``;
    ``PointObstacle(points, cell_units)`` (hashed points for the tips' contact test),
    ``tree_obstacle(tree)``. Rules: ``deflect90`` (Figure 3), ``die``, ``deflect45`` (Figure S3).
``pairs``
    ``apart_pair``, ``nearby_pair`` (Figure 3c), ``phase_pair`` (Figure 3f; B is growth time of
    one instance), ``centre_distance``; all keyed by (seed, scene, parameters, replicate).
``bodies``
    ``tree_body(tree, voxel_units)``: the tree's tube as a ``tangle.geometry.Body``.
``push``
    ``PushParams``; ``apart_trajectories`` (Figure 3d 'A', S4) and ``control_trajectories``
    through the engine's ``tangle.motion.push_and_jiggle``.
``entanglement``
    ``DragParams``; ``drag_curve`` and ``phase_instances`` (drag test, threshold pi d^3).
``ensembles``, ``renders``
    grown-nearby tables, example trees, point tables for 3D renders.
``summary``, ``tables``
    statistics (paper's z, Welch t, Wilson intervals, claims), panel tables and paper rows.
``setup``, ``jobs``, ``accuracy``
    the ``trees:`` config section as ``TreesSetup``; job splitting; accuracy-vs-cost rows.
"""
