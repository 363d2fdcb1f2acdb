"""Labels and markers of a panoramic frame, drawn in the frame itself after the resample.

Drawn in the cube faces they would be sized in face texels (up to about half the size near a face's
edge, where a texel covers less of the picture) and cut where a label crosses into the next face.  Here
each body is projected by the lens' law (core.panorama.image_coords), its disc's radius from the image's
local scale at its direction, and overlays.label_layout places the labels at the frame's own size, so a
label has the same size everywhere and is drawn whole.  Markers are overlays' marker discs at those
pixels.  The orbit lines stay in the faces.  No depth buffer here: a label or marker whose body's centre a
nearer body's disc covers is left out, as label_layout does.
"""
from __future__ import annotations

import math

import numpy as np

from ..core import floats
from ..core import panorama as core
from ..scene.ownership import shown_bodies
from . import frame_state, overlays
from .matrices import ops as M

_STEP = 1e-4                       # radians: the finite step of the image's local scale


def project_bodies(lens, positions, radii, view, size):
    """overlays.project_bodies() in a width x height frame of `lens`: {name: (x px, y px from the top, disc
    radius px, eye distance, 0.0)} of the bodies the frame shows.  view: world -> camera (4x4 float64)."""
    w, h = size
    names = [n for n in positions]
    if not names:
        return {}
    view = np.asarray(view, dtype=np.float64)
    eye = np.array([floats.xyz(positions[n]) for n in names], dtype=np.float64) @ view[:3, :3].T + view[:3, 3]
    dist = np.linalg.norm(eye, axis=1)
    d = eye / np.where(dist > 0.0, dist, 1.0)[:, None]
    helper = np.where(np.abs(d[:, 1:2]) < 0.9, [[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
    t1 = np.cross(d, helper)
    t1 /= np.linalg.norm(t1, axis=1)[:, None]
    t2 = np.cross(d, t1)
    u, v, ok = core.image_coords(lens, d)
    scales = []
    for t in (t1, t2):                # pixels per radian along two tangents of the view sphere
        q = d + _STEP * t
        qu, qv, _ = core.image_coords(lens, q / np.linalg.norm(q, axis=1)[:, None])
        scales.append(np.hypot((qu - u) * w, (qv - v) * h) / _STEP)
    scale = np.sqrt(scales[0] * scales[1])
    out = {}
    for i, name in enumerate(names):
        r = float(radii.get(name, 0.0))
        if not ok[i] or dist[i] <= r:
            continue
        out[name] = (float(u[i] * w), float((1.0 - v[i]) * h), math.asin(min(1.0, r / dist[i])) * float(scale[i]),
                     float(dist[i]), 0.0)
    return out


def _covered(name, projected):
    x, y, _, dist, _ = projected[name]
    return any(o != name and d < dist and math.hypot(x - ox, y - oy) < r for o, (ox, oy, r, d, _) in projected.items())


def prepare(scene, depsgraph, view, lens, size, *, frame, for_render):
    """The call that draws the labels and markers (overlays.settings) of a panoramic frame into the bound
    framebuffer, its viewport the frame's; None when neither is shown."""
    s = overlays.settings(scene)
    if not (s["labels"] or s["markers"]):
        return None
    objs = {n: o for n, o in shown_bodies(scene, depsgraph.view_layer, for_render).items() if n != "Stars"}
    worlds = frame_state.world_matrices(scene, depsgraph, objs, frame)
    positions = {n: M.point(wm) for n, wm in worlds.items()}
    radii = overlays.body_radii(scene)
    projected = project_bodies(lens, positions, radii, view, size)
    w, h = size
    layout = overlays.label_layout(projected, overlays.text_size_fn(overlays.font_px(size)), size) \
        if s["labels"] else None
    markers = ()
    if s["markers"]:
        # overlays' marker discs through an orthographic projection of the frame: each body at its pixel
        # (NDC), one unit in front of the eye, its disc's radius in NDC units of the frame's height.
        dots = {n: (2.0 * x / w - 1.0, 1.0 - 2.0 * y / h, -1.0) for n, (x, y, _, _, _) in projected.items()
                if not _covered(n, projected)}
        dot_radii = {n: 2.0 * projected[n][2] / h for n in dots}
        ortho = np.diag([1.0, 1.0, 0.0, 1.0])
        markers = overlays.marker_blocks(dots, dot_radii, np.eye(4), ortho, size)
    return lambda: overlays.draw_prepared(None, markers, layout, size, encode_srgb=False, depth_test=False)
