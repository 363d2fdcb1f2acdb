"""How far a body's tessellated mesh lies inside and outside its true ellipsoid (for the edge mask and the Sun's limb)."""
from __future__ import annotations

import numpy as np

from ..scene.mesh import mesh_arrays

_inner = {}


def inner_radius(me, radii):
    """The smallest distance from the centre to a face plane of the mesh, in unit-sphere space of `radii`
    (1 for the true ellipsoid; a UV sphere's facets lie inside it), and the largest vertex radius."""
    key = (me.session_uid, len(me.vertices), len(me.loops), tuple(round(r, 9) for r in radii))
    hit = _inner.get(key)
    if hit is None:
        if len(_inner) > 256:
            _inner.clear()
        co = np.asarray(mesh_arrays(me)[0], dtype=np.float64).reshape(-1, 3, 3) / np.asarray(radii, np.float64)
        n = np.cross(co[:, 1] - co[:, 0], co[:, 2] - co[:, 0])
        norm = np.linalg.norm(n, axis=1)
        ok = norm > 1e-12 * max(float(norm.max()), 1e-300)
        dist = np.abs(np.einsum("ij,ij->i", n[ok], co[ok, 0])) / norm[ok]
        hit = _inner[key] = (float(dist.min()) if len(dist) else 0.0,
                       float(np.linalg.norm(co.reshape(-1, 3), axis=1).max()))
    return hit
