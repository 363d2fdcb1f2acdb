"""Exact ray-traced reference frames: one ray per pixel centre, analytic ellipsoids, the lighting
reference for shading.  No tessellation, so silhouettes and normals are exact.

Bodies are given as dicts: world (4x4 object -> world), radii (a, b, c) in object space,
material (lighting dict), albedo (flat linear RGB) and unlit (True: the light's colour, no shading).
Eclipse shadows (render(..., sun_radius=R)): the point light is a sphere of radius R and every
body with a `shadow_radius` is a sphere of that radius at its world origin that hides part of
it from the others (glsl_reference.shadows); the visible fraction multiplies the diffuse and
specular terms only, exactly, since they are the only terms linear in the light's colour.
"""
from __future__ import annotations

import numpy as np

from . import lighting, shadows


def camera_rays(width, height, view, projection):
    """Ray origins (3,) and unit directions (h, w, 3) through pixel centres (row 0 = bottom)."""
    inv_proj = np.linalg.inv(np.asarray(projection, dtype=np.float64))
    cam_to_world = np.linalg.inv(np.asarray(view, dtype=np.float64))
    x = (np.arange(width) + 0.5) / width * 2 - 1
    y = (np.arange(height) + 0.5) / height * 2 - 1
    X, Y = np.meshgrid(x, y)
    ndc = np.stack([X, Y, np.ones_like(X), np.ones_like(X)], axis=-1)
    cam = ndc @ inv_proj.T
    cam = cam[..., :3] / cam[..., 3:4]
    d = cam @ cam_to_world[:3, :3].T
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    return cam_to_world[:3, 3], d


def intersect(origin, dirs, world, radii):
    """Distance along each ray to the first hit of an ellipsoid (inf where missed), and normals."""
    inv = np.linalg.inv(np.asarray(world, dtype=np.float64))
    scale = 1.0 / np.asarray(radii, dtype=np.float64)
    o = (inv[:3, :3] @ origin + inv[:3, 3]) * scale              # ray in unit-sphere space
    d = (dirs @ inv[:3, :3].T) * scale
    a = np.einsum("...i,...i", d, d)
    b = np.einsum("...i,i", d, o)                                 # half of the linear coefficient
    c = o @ o - 1.0
    # Stable roots (Haines et al., Ray Tracing Gems ch. 7): avoid b^2 - c cancellation far away.
    f = o - (b / a)[..., None] * d
    disc = a * (1.0 - np.einsum("...i,...i", f, f))               # = b^2 - a c, computed stably
    hit = disc >= 0
    with np.errstate(invalid="ignore", divide="ignore"):
        q = -(b + np.copysign(np.sqrt(np.where(hit, disc, 0.0)), b))
        t0, t1 = c / q, q / a
        near = np.minimum(t0, t1)
        far = np.maximum(t0, t1)
        t = np.where(near > 0, near, far)
    t = np.where(hit & (t > 0), t, np.inf)
    p_obj = o + d * np.where(np.isfinite(t), t, 0.0)[..., None]  # on the unit sphere
    n_obj = p_obj * scale                                         # gradient of the ellipsoid
    n_world = n_obj @ inv[:3, :3]                                 # inverse-transpose
    return t, n_world


def render(width, height, view, projection, bodies, *, light, global_ambient, model="blinn",
           background=(0.0, 0.0, 0.0), normals_out=None, sun_radius=None, sunlight_out=None):
    """(colour (h, w, 3) linear float64, index (h, w) of the body hit or -1).

    normals_out: optional (h, w, 3) array that receives the unit surface normals.
    sun_radius: the point light's radius (world units): turns on eclipse shadows.
    sunlight_out: optional (h, w) array that receives each pixel's visible fraction of the light.
    """
    if sun_radius is not None and light.get("directional"):
        raise ValueError("sun_radius: eclipse shadows need a point light, not a directional one")
    origin, dirs = camera_rays(width, height, view, projection)
    best = np.full((height, width), np.inf)
    index = np.full((height, width), -1)
    normals = np.zeros((height, width, 3))
    for i, body in enumerate(bodies):
        t, n = intersect(origin, dirs, body["world"], body["radii"])
        closer = t < best
        best[closer] = t[closer]
        index[closer] = i
        normals[closer] = n[closer]
    if normals_out is not None:
        length = np.linalg.norm(normals, axis=-1, keepdims=True)
        normals_out[...] = np.where(length > 0, normals / np.where(length > 0, length, 1.0), 0.0)
    colour = np.empty((height, width, 3))
    colour[:] = background
    for i, body in enumerate(bodies):
        sel = index == i
        if not np.any(sel):
            continue
        if body.get("unlit"):
            colour[sel] = light["color"]
            continue
        P = origin + dirs[sel] * best[sel][:, None]
        T = np.broadcast_to(np.asarray(body["albedo"], dtype=np.float64), P.shape)
        kw = dict(eye=origin, material=body["material"], global_ambient=global_ambient, model=model)
        lit = lighting.shade(P, normals[sel], T, light=light, **kw)
        if sun_radius is None:
            colour[sel] = lit
            continue
        others = [b for j, b in enumerate(bodies) if j != i and b.get("shadow_radius")]
        f = shadows.sunlight(P, light["position"], sun_radius,
                             [np.asarray(b["world"], dtype=np.float64)[:3, 3] for b in others],
                             [b["shadow_radius"] for b in others]) if others else np.ones(len(P))
        dark = lighting.shade(P, normals[sel], T, light={**light, "color": [0.0, 0.0, 0.0]}, **kw)
        colour[sel] = dark + f[:, None] * (lit - dark)
        if sunlight_out is not None:
            sunlight_out[sel] = f
    return colour, index
