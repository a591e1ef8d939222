"""A tree as a rigid body of the engine: balls of radius d/2 on its centreline (a tube of
diameter d), voxelised by ``tangle.geometry``. Lengths in simulation units."""

from __future__ import annotations

import numpy as np

from tangle.geometry.bodies import Body
from tangle.geometry.solid import solid_from_ellipsoids
from tangle.trees.growth import Tree


def tree_body(tree: Tree, voxel_units: float, supersample: int = 4) -> Body:
    """The tube of ``tree`` voxelised at ``voxel_units`` with ``supersample`` lines per voxel side.

    The centreline stands in for the body's boundary points: only the solid enters overlap volumes
    and collisions.
    """
    c = tree.centreline
    if len(c) == 0:
        raise ValueError("tree has no deposited points")
    r = np.full((len(c), 3), tree.params.diameter_units / 2)
    solid = solid_from_ellipsoids(c, r, np.broadcast_to(np.eye(3), (len(c), 3, 3)), voxel_units,
                                  supersample)
    return Body(solid, c, name="tree")
