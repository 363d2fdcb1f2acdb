"""The exact ray tracer (raytrace.py) with Saturn's rings: one ray per pixel centre, analytic
ellipsoids and the analytic ring plane, shaded with the float64 references.

- a ring-plane hit in front of whatever the pixel shows is composited over it, premultiplied:
  colour = att Lc (I/F x planet shadow) + (1 - opacity) behind (rings.shade);
- Saturn's diffuse and specular terms are multiplied by the rings' shadow (rings.ring_shadow);
  emissive and ambient terms are not (the shadow blocks only the direct light).
rg (the ring block of rings.py) is given in world coordinates: centre = Saturn's centre.
"""
from __future__ import annotations

import numpy as np

from . import lighting, raytrace, rings


def _light_dirs(P, light):
    lpos = np.asarray(light["position"], dtype=np.float64)
    if light["directional"]:
        return np.broadcast_to(lpos / np.linalg.norm(lpos), P.shape), np.ones(P.shape[0])
    to = lpos - P
    d = np.linalg.norm(to, axis=1)
    att = 1.0 / (light["kc"] + light["kl"] * d + light["kq"] * d * d)
    return to / np.maximum(d, 1e-300)[:, None], att


def render(width, height, view, projection, bodies, saturn, rg, table, *, light, global_ambient,
           model="blinn", background=(0.0, 0.0, 0.0)):
    """(colour (h, w, 3) linear float64, index (h, w): body hit, -1 nothing, -2 the rings in front).

    saturn: index of Saturn in bodies; the other arguments as raytrace.render."""
    origin, dirs = raytrace.camera_rays(width, height, view, projection)
    best = np.full((height, width), np.inf)
    index = np.full((height, width), -1)
    normals = np.zeros((height, width, 3))
    for i, body in enumerate(bodies):
        t, n = raytrace.intersect(origin, dirs, body["world"], body["radii"])
        closer = t < best
        best[closer], index[closer], normals[closer] = t[closer], i, n[closer]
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
        base, diffuse, spec = lighting.terms(P, normals[sel], T, eye=origin, light=light,
                                             material=body["material"], global_ambient=global_ambient,
                                             model=model)
        if i == saturn:
            L, _ = _light_dirs(P, light)
            shadow = rings.ring_shadow(P, L, rg, table)[:, None]
            diffuse, spec = diffuse * shadow, spec * shadow
        colour[sel] = base + diffuse + spec
    # the ring plane
    n = np.asarray(rg["pole"], dtype=np.float64)
    denom = dirs @ n
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(denom != 0, ((rg["centre"] - origin) @ n) / denom, np.inf)
    P = origin + dirs * np.where(np.isfinite(t), t, 0.0)[..., None]
    rel = P - rg["centre"]
    r = np.sqrt(np.maximum(0.0, np.einsum("...i,...i", rel, rel) - (rel @ n) ** 2))
    hit = (t > 0) & (t < best) & (r >= rg["r_in"]) & (r <= rg["r_out"])
    if np.any(hit):
        Ph = P[hit]
        L, att = _light_dirs(Ph, light)
        s = rings.shade(Ph, -dirs[hit], L, rg, table)
        lc = np.asarray(light["color"], dtype=np.float64)
        colour[hit] = att[:, None] * lc * s[:, :3] + (1.0 - s[:, 3:4]) * colour[hit]
        index[hit] = -2
    return colour, index
