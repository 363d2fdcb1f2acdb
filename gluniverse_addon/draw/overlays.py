"""Orbit lines, markers and labels over the bodies (viewport and GL_UNIVERSE frames).

Geometry is formed on the CPU in float64 from camera-relative positions (view @ world) and
handed to the GPU in NDC, so a line far from the origin does not jitter.  Lines and marker
discs are triangles whose fragment coverage falls off over one pixel (antialiased without
line_width_set); they test the bodies' depth buffer but do not write it.  Labels are drawn
with blf, placed just outside the body's disc (or marker), and skipped where a nearer body's
disc covers the body's centre or the label's box.
"""
from __future__ import annotations

import math

import numpy as np

from ..core import bodies as core_bodies
from ..core import orbits

LINE_HALF_WIDTH_PX = 0.75
LINE_ALPHA = 0.85
LINE_FADE = 0.9            # alpha falls by this fraction from the body to the path's far end
MARKER_RADIUS_PX = 2.0     # bodies with a smaller disc get a dot of this radius
LABEL_GAP_PX = 4.0
LABEL_ORDER = ("Sun", "Mercury", "Venus", "Earth", "Mars", "Jupiter", "Saturn", "Uranus", "Neptune",
               "Pluto", "Moon")


def settings(scene):
    g = getattr(scene, "gl_universe", None)
    return {"orbits": bool(getattr(g, "show_orbits", False)), "labels": bool(getattr(g, "show_labels", False)),
            "markers": bool(getattr(g, "show_markers", True))}


def body_colour(name):
    """The body's flat colour from bodies.toml, lifted towards white so it reads on black."""
    try:
        c = np.asarray(core_bodies.get(name).flat_color, dtype=np.float64)
    except (KeyError, ValueError):
        c = np.ones(3)
    return 0.35 + 0.65 * c / max(c.max(), 1e-6)


# ----------------------------------------------------------------------------- geometry (NumPy)

def to_clip(points, view, projection):
    """Clip coordinates (n, 4) of world points (n, 3): camera-relative in float64 first."""
    p = np.asarray(points, dtype=np.float64)
    eye = p @ np.asarray(view, dtype=np.float64)[:3, :3].T + np.asarray(view, dtype=np.float64)[:3, 3]
    return np.concatenate([eye, np.ones((len(p), 1))], axis=1) @ np.asarray(projection, dtype=np.float64).T


def _clip_near(a, b):
    """Segments a->b (n, 4) clipped to the near plane z >= -w; returns (a, b, keep)."""
    da, db = a[:, 2] + a[:, 3], b[:, 2] + b[:, 3]
    keep = (da >= 0) | (db >= 0)
    t = np.where(da != db, da / np.where(da != db, da - db, 1.0), 0.0)[:, None]
    cut = a + t * (b - a)
    a = np.where((da < 0)[:, None], cut, a)
    b = np.where((db < 0)[:, None], cut, b)
    return a, b, keep


def line_geometry(points, alphas, colour, view, projection, size, half_width=LINE_HALF_WIDTH_PX):
    """Triangles of an antialiased polyline: (pos NDC (k, 3), color (k, 4), shape (k, 3)).

    Each segment is a quad (half_width + 1 px to each side, no end caps, so joints of the short
    segments of a smooth path are not covered twice) whose shape.x runs from -(half_width + 1)
    to +(half_width + 1) px across the line.
    """
    w, h = size
    c = to_clip(points, view, projection)
    a, b, keep = _clip_near(c[:-1], c[1:])
    al = np.asarray(alphas, dtype=np.float64)
    aa, ab = al[:-1][keep], al[1:][keep]
    a, b = a[keep], b[keep]
    if not len(a):
        return np.zeros((0, 3)), np.zeros((0, 4)), np.zeros((0, 3))
    na, nb = a[:, :3] / a[:, 3:], b[:, :3] / b[:, 3:]
    half = np.array([w / 2.0, h / 2.0])
    pa, pb = na[:, :2] * half, nb[:, :2] * half                       # pixels from the centre
    d = pb - pa
    length = np.linalg.norm(d, axis=1)
    ok = length > 1e-9
    d = np.where(ok[:, None], d / np.where(ok, length, 1.0)[:, None], np.array([1.0, 0.0]))
    n = np.stack([-d[:, 1], d[:, 0]], axis=1)
    ext = half_width + 1.0
    corners = []
    for end, p, z in ((0, pa, na[:, 2]), (1, pb, nb[:, 2])):
        for side in (-1.0, 1.0):
            xy = p + side * ext * n
            corners.append((np.concatenate([xy / half, z[:, None]], axis=1), side * ext, end))
    order = (0, 1, 3, 0, 3, 2)                                         # two triangles per quad
    pos = np.stack([corners[i][0] for i in order], axis=1).reshape(-1, 3)
    across = np.array([corners[i][1] for i in order])
    shape = np.zeros((len(a), 6, 3))
    shape[..., 0] = across
    shape[..., 2] = half_width
    alpha = np.stack([aa if corners[i][2] == 0 else ab for i in order], axis=1)
    color = np.empty((len(a), 6, 4))
    color[..., :3] = colour
    color[..., 3] = alpha
    return pos, color.reshape(-1, 4), shape.reshape(-1, 3)


def disc_geometry(centre_ndc, radius_px, colour, size):
    """Two triangles of an antialiased disc of radius_px at centre_ndc (x, y, z)."""
    w, h = size
    ext = radius_px + 1.0
    offs = np.array([[-1, -1], [1, -1], [1, 1], [-1, -1], [1, 1], [-1, 1]], dtype=np.float64) * ext
    pos = np.empty((6, 3))
    pos[:, 0] = centre_ndc[0] + offs[:, 0] * 2.0 / w
    pos[:, 1] = centre_ndc[1] + offs[:, 1] * 2.0 / h
    pos[:, 2] = centre_ndc[2]
    shape = np.concatenate([offs, np.full((6, 1), radius_px)], axis=1)
    color = np.tile(np.append(np.asarray(colour, dtype=np.float64)[:3], 1.0), (6, 1))
    return pos, color, shape


def project_bodies(positions, radii, view, projection, size):
    """{name: (x_px, y_px from the top, radius_px, eye distance, ndc_z of the near point)} for the
    bodies in front of the eye; radius_px is the disc's apparent radius (perspective)."""
    w, h = size
    view = np.asarray(view, dtype=np.float64)
    proj = np.asarray(projection, dtype=np.float64)
    out = {}
    for name, p in positions.items():
        eye = view[:3, :3] @ np.asarray(p, dtype=np.float64) + view[:3, 3]
        dist = float(np.linalg.norm(eye))
        r = float(radii.get(name, 0.0))
        if eye[2] >= 0 or dist <= r:
            continue
        c = proj @ np.append(eye, 1.0)
        x, y = (c[0] / c[3] + 1) / 2 * w, (1 - c[1] / c[3]) / 2 * h
        if proj[3, 3] == 0:      # perspective: the sphere's angular radius on the image plane
            rad = math.tan(math.asin(min(1.0, r / dist))) * proj[1, 1] * h / 2
        else:
            rad = r * proj[1, 1] * h / 2
        near = eye * (1.0 - min(1.0, 1.01 * r / dist))                  # the sphere's nearest point
        cn = proj @ np.append(near, 1.0)
        out[name] = (x, y, rad, dist, float(np.clip(cn[2] / cn[3], -1.0, 1.0)))
    return out


def label_layout(projected, text_size, size, *, marker_radius=MARKER_RADIUS_PX):
    """[(name, x, y, width, height)] label boxes (pixels, y down, (x, y) the top-left corner).

    text_size(name) -> (width, height) px.  A label sits LABEL_GAP_PX outside the body's disc
    (or marker): right, left, above or below, the first that overlaps no placed label and no
    disc, else the first that overlaps no placed label and no nearer body's disc.  It is
    skipped when a nearer body's disc covers the body's centre, or when no place qualifies.
    """
    w, h = size
    placed = []
    names = [n for n in LABEL_ORDER if n in projected] + [n for n in projected if n not in LABEL_ORDER]
    for name in names:
        x, y, rad, dist, _ = projected[name]
        if not (0 <= x < w and 0 <= y < h):
            continue
        if any(o != name and d < dist and math.hypot(x - ox, y - oy) < r for o, (ox, oy, r, d, _) in projected.items()):
            continue
        tw, th = text_size(name)
        reach = max(rad, marker_radius) + LABEL_GAP_PX
        candidates = [(x + reach, y - th / 2), (x - reach - tw, y - th / 2),
                      (x - tw / 2, y - reach - th), (x - tw / 2, y + reach)]
        best = None
        for bx, by in candidates:
            box = (bx, by, tw, th)
            if not (bx >= 0 and bx + tw <= w and by >= 0 and by + th <= h):
                continue
            if _overlaps_any(box, [p[1:] for p in placed]) or _under_disc(box, name, projected, dist):
                continue
            if not _under_disc(box, name, projected, math.inf, marker_radius):
                best = box
                break
            best = best or box
        if best is not None:
            placed.append((name, *best))
    return placed


def _overlaps_any(box, boxes):
    x, y, bw, bh = box
    return any(x < ox + ow and ox < x + bw and y < oy + oh and oy < y + bh for ox, oy, ow, oh in boxes)


def _under_disc(box, name, projected, max_dist, min_radius=0.0):
    """True when the box touches the disc (at least min_radius px) of another body nearer than max_dist."""
    x, y, bw, bh = box
    for other, (ox, oy, r, d, _) in projected.items():
        if other == name or d >= max_dist:
            continue
        cx, cy = min(max(ox, x), x + bw), min(max(oy, y), y + bh)       # the box's nearest point
        if math.hypot(ox - cx, oy - cy) < max(r, min_radius):
            return True
    return False


# ----------------------------------------------------------------------------- scene access

def body_radii(scene):
    """{name: equatorial radius in scene units} of the scene's bodies (not the sky)."""
    from ..scene import body_objects
    out = {}
    for name, ob in body_objects(scene).items():
        if name == "Stars":
            continue
        g = getattr(ob, "gl_universe", None)
        r = getattr(g, "radius", None)
        out[name] = float(r) if r else float(max(ob.dimensions)) / 2.0
    return out


def _hidden(scene, for_render):
    """Names of the bodies hidden in this kind of drawing (hide_render / hide_viewport)."""
    from ..scene import body_objects
    return {n for n, ob in body_objects(scene).items() if (ob.hide_render if for_render else ob.hide_viewport)}


def _orbit_paths(scene, positions):
    """{name: (age, points)} for the bodies in `positions`, shifted so point 0 is the body."""
    g = getattr(scene, "gl_universe", None)
    if getattr(g, "preset", None) != "solar_system":
        return {}
    from ..scene import frame_to_jd
    frame = scene.frame_current + scene.frame_subframe
    jd = frame_to_jd(scene, frame)
    span = abs(frame_to_jd(scene, scene.frame_end) - frame_to_jd(scene, scene.frame_start))
    mode, focus = getattr(g, "scale", "compressed"), getattr(g, "focus", "Sun") or "Sun"
    out = {}
    for name, p in positions.items():
        if name == "Stars" or name not in core_bodies.BODY_NAMES:
            continue
        # The Sun about a true-scale focus is no ellipse: its path over the animation.  The Moon
        # gets one sidereal month (over a long animation its precessing loops become a rope).
        cached = _paths.path(name, jd, mode=mode, focus=focus, span_days=span if name == "Sun" else None)
        age, pts = cached
        if len(pts):
            out[name] = (age, pts + (np.asarray(p, dtype=np.float64) - pts[0]))
    return out


_paths = orbits.PathCache()
_font = {"id": 0}


def text_size_fn(font_px):
    import blf
    fid = _font["id"]

    def measure(name):
        blf.size(fid, font_px)
        tw, _ = blf.dimensions(fid, name)
        return tw, font_px
    return measure


def draw_overlays(scene, positions, view, projection, size, *, encode_srgb, for_render):
    """Orbit lines, markers and labels into the bound framebuffer, over the bodies.

    positions: {body name: float64 (3,) world position at this frame}; view, projection:
    float64 4x4; size: (width, height) px.  Uses the bound depth buffer (bodies hide lines and
    markers) without writing it; restores Blender's GPU state.  `for_render` picks the frame's
    visibility (hide_render) over the viewport's.
    """
    import gpu
    from gpu_extras.batch import batch_for_shader
    from .overlay_shaders import line_shader
    w, h = int(size[0]), int(size[1])
    if w < 1 or h < 1:
        raise ValueError(f"size: width and height must be >= 1, got {size!r}")
    s = settings(scene)
    if not (s["orbits"] or s["labels"] or s["markers"]):
        return
    view = np.asarray(view, dtype=np.float64)
    proj = np.asarray(projection, dtype=np.float64)
    hidden = _hidden(scene, for_render)
    positions = {n: np.asarray(p, dtype=np.float64) for n, p in positions.items() if n != "Stars" and n not in hidden}
    radii = body_radii(scene)
    projected = project_bodies(positions, radii, view, proj, (w, h))
    parts = []
    if s["orbits"]:
        for name, (age, pts) in _orbit_paths(scene, positions).items():
            alpha = LINE_ALPHA * (1.0 - LINE_FADE * age)
            parts.append(line_geometry(pts, alpha, body_colour(name), view, proj, (w, h)))
    if s["markers"]:
        for name, (x, y, rad, _, z) in projected.items():
            if rad < MARKER_RADIUS_PX:
                ndc = (2 * x / w - 1, 1 - 2 * y / h, z)
                parts.append(disc_geometry(ndc, MARKER_RADIUS_PX, body_colour(name), (w, h)))
    saved = (gpu.state.depth_test_get(), gpu.state.depth_mask_get(), gpu.state.blend_get())
    try:
        gpu.state.depth_mask_set(False)
        gpu.state.blend_set("ALPHA")
        parts = [p for p in parts if len(p[0])]
        if parts:
            gpu.state.depth_test_set("LESS_EQUAL")
            shader = line_shader()
            data = {"pos": np.concatenate([p[0] for p in parts]).astype(np.float32),
                    "color": np.concatenate([p[1] for p in parts]).astype(np.float32),
                    "shape": np.concatenate([p[2] for p in parts]).astype(np.float32)}
            batch = batch_for_shader(shader, "TRIS", data)
            shader.bind()
            shader.uniform_float("target", (1.0 if encode_srgb else 0.0, 0.0, 0.0, 0.0))
            batch.draw(shader)
        if s["labels"]:
            gpu.state.depth_test_set("NONE")
            _draw_labels(projected, (w, h))
    finally:
        gpu.state.depth_test_set(saved[0])
        gpu.state.depth_mask_set(saved[1])
        gpu.state.blend_set(saved[2])


def font_px(size):
    """Label size: 12 px at 720 lines, at least 10 px."""
    return max(10, round(size[1] / 60))


def _draw_labels(projected, size):
    import blf
    import gpu
    from mathutils import Matrix
    w, h = size
    px = font_px(size)
    fid = _font["id"]
    layout = label_layout(projected, text_size_fn(px), size)
    with gpu.matrix.push_pop(), gpu.matrix.push_pop_projection():
        gpu.matrix.load_identity()
        gpu.matrix.load_projection_matrix(Matrix(((2 / w, 0, 0, -1), (0, 2 / h, 0, -1), (0, 0, -1, 0),
                                                  (0, 0, 0, 1))))
        blf.size(fid, px)
        for name, x, y, _, th in layout:
            c = body_colour(name)
            blf.color(fid, float(c[0]), float(c[1]), float(c[2]), 1.0)
            blf.position(fid, x, h - (y + 0.78 * th), 0)          # blf: baseline, y up
            blf.draw(fid, name)
