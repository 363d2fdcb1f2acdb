"""UV-sphere tessellation as arrays, and the segment count a screen size needs.

The seam column is duplicated (u = 0 and u = 1) and each pole is one vertex per column,
so every vertex has one UV.  Normals are the exact ellipsoid normals.
Silhouette error of a UV sphere with rings = segments / 2 is about (pi / S)^2 of the radius
(shared/reference numerics notes, measured), so a sphere of on-screen radius R px stays
within 0.5 px for S >= pi * sqrt(2 R).
"""
from __future__ import annotations

import math

import numpy as np

MIN_SEGMENTS, MIN_RINGS = 32, 32        # the 2016 spheres: 32 slices x 32 stacks


def segments_for(radius_px: float, tolerance_px: float = 0.5) -> int:
    """Smallest even segment count whose silhouette error is <= tolerance_px."""
    s = math.pi * math.sqrt(max(radius_px, 0.0) / max(tolerance_px, 1e-9))
    return max(MIN_SEGMENTS, 2 * math.ceil(s / 2))


def uv_sphere(segments: int, rings: int, radius_eq: float = 1.0, radius_polar: float = 1.0):
    """(positions (v, 3), normals (v, 3), uvs (v, 2), triangles (t, 3)) of a UV ellipsoid.

    z is the pole; u = 0 lies on +x (the prime meridian), increasing eastward (toward +y).
    """
    u = np.arange(segments + 1) / segments
    v = np.arange(rings + 1) / rings                  # 0 at the south pole
    lon = 2 * np.pi * u
    lat = np.pi * (v - 0.5)
    lon_g, lat_g = np.meshgrid(lon, lat)              # (rings + 1, segments + 1)
    c = np.cos(lat_g)
    unit = np.stack([c * np.cos(lon_g), c * np.sin(lon_g), np.sin(lat_g)], axis=-1)
    unit[0, :] = (0.0, 0.0, -1.0)
    unit[-1, :] = (0.0, 0.0, 1.0)
    axes = np.array([radius_eq, radius_eq, radius_polar])
    positions = unit * axes
    normals = unit / axes
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    uv_u, uv_v = np.meshgrid(u, v)
    uvs = np.stack([uv_u, uv_v], axis=-1)
    idx = np.arange((rings + 1) * (segments + 1)).reshape(rings + 1, segments + 1)
    a, b = idx[:-1, :-1], idx[:-1, 1:]
    c_, d = idx[1:, :-1], idx[1:, 1:]
    lower = np.stack([a, b, d], axis=-1)[1:]           # skip degenerate triangles at the south pole
    upper = np.stack([a, d, c_], axis=-1)[:-1]         # ... and at the north pole
    tris = np.concatenate([lower.reshape(-1, 3), upper.reshape(-1, 3)])
    return (positions.reshape(-1, 3), normals.reshape(-1, 3), uvs.reshape(-1, 2), tris.astype(np.int32))


def silhouette_error(segments: int, rings: int) -> float:
    """Worst radial gap between a unit UV sphere and its facets (fraction of the radius)."""
    # The gap is largest at a facet centre on the equator: cos of half the angular steps.
    return 1.0 - math.cos(math.pi / segments) * math.cos(math.pi / (2 * rings))
