"""Orbit lines, markers and labels over the bodies (viewport and GL_UNIVERSE frames).

Lines are formed on the CPU in float64 from camera-relative positions (view @ world) and handed
to the GPU in NDC, so a line far from the origin does not jitter; markers go over as the bodies'
camera-relative centres (float64 sums, cast to float32) and the GPU projects them (marker_vert.glsl).
Lines and marker discs are triangles whose fragment coverage falls off over one pixel (antialiased
without line_width_set); they test the bodies' depth buffer but do not write it.  Labels are drawn
with blf, placed just outside the body's disc (or marker), and skipped where a nearer body's
disc covers the body's centre or the label's box.
"""
from __future__ import annotations

import math
import struct

import numpy as np

from ..core import bodies as core_bodies
from ..core import floats
from . import batches
from .cache import CACHE
from .overlay_shaders import line_shader, marker_shader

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
    """The body's flat colour from bodies.toml, lifted towards white so it reads on black (read-only)."""
    out = CACHE.body_colours.get(name)
    if out is None:
        try:
            c = np.asarray(core_bodies.get(name).flat_color, dtype=np.float64)
        except (KeyError, ValueError):
            c = np.ones(3)
        out = CACHE.body_colours[name] = 0.35 + 0.65 * c / max(c.max(), 1e-6)
        out.setflags(write=False)
    return out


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
    return lines_geometry([(points, alphas, colour)], view, projection, size, half_width)


def lines_geometry(lines, view, projection, size, half_width=LINE_HALF_WIDTH_PX):
    """line_geometry of several polylines [(points, alphas, colour)] in one NumPy pass, concatenated in
    order (the same arithmetic per segment; no segment joins the end of one line to the next)."""
    w, h = size
    pts, first, alphas, colours = [], [], [], []
    n = 0
    for points, al, colour in lines:
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        m = len(points)
        pts.append(points)
        alphas.append(np.broadcast_to(np.asarray(al, dtype=np.float64), (m,)))
        if m > 1:
            first.append(np.arange(n, n + m - 1))
            colours.append(np.broadcast_to(np.asarray(colour, dtype=np.float64)[:3], (m - 1, 3)))
        n += m
    if not first:
        return np.zeros((0, 3)), np.zeros((0, 4)), np.zeros((0, 3))
    c = to_clip(np.concatenate(pts), view, projection)
    start = np.concatenate(first)
    a, b, keep = _clip_near(c[start], c[start + 1])
    al = np.concatenate(alphas)
    aa, ab = al[start][keep], al[start + 1][keep]
    a, b = a[keep], b[keep]
    seg_colour = np.concatenate(colours)[keep]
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
    k = len(a)
    corners = {}
    for end, p in ((0, pa), (1, pb)):
        for side in (-1.0, 1.0):
            corners[end, side] = (p + side * ext * n) / half
    pos = np.empty((k, 6, 3))
    shape = np.zeros((k, 6, 3))
    color = np.empty((k, 6, 4))
    color[..., :3] = seg_colour[:, None, :]
    # Two triangles per quad: (start, -), (start, +), (end, +), (start, -), (end, +), (end, -).
    for slot, (end, side) in enumerate(((0, -1.0), (0, 1.0), (1, 1.0), (0, -1.0), (1, 1.0), (1, -1.0))):
        pos[:, slot, :2] = corners[end, side]
        pos[:, slot, 2] = (na if end == 0 else nb)[:, 2]
        shape[:, slot, 0] = side * ext
        color[:, slot, 3] = aa if end == 0 else ab
    shape[..., 2] = half_width
    return pos.reshape(-1, 3), color.reshape(-1, 4), shape.reshape(-1, 3)


def project_bodies(positions, radii, view, projection, size):
    """{name: (x_px, y_px from the top, radius_px, eye distance, ndc_z of the near point)} for the
    bodies in front of the eye; radius_px is the disc's apparent radius (perspective).  positions: {name:
    (3,) world position} (arrays or tuples of floats).  Plain floats, written out: for a dozen bodies
    NumPy's per-call overhead costs more than the arithmetic."""
    w, h = size
    if not positions:
        return {}
    v = np.asarray(view, dtype=np.float64).tolist()
    (v00, v01, v02, v03), (v10, v11, v12, v13), (v20, v21, v22, v23) = v[0], v[1], v[2]
    (p00, p01, p02, p03), (p10, p11, p12, p13), (p20, p21, p22, p23), (p30, p31, p32, p33) = \
        np.asarray(projection, dtype=np.float64).tolist()
    perspective = p33 == 0
    out = {}
    for name, pos in positions.items():
        px, py, pz = floats.xyz(pos)
        ex = v00 * px + v01 * py + v02 * pz + v03
        ey = v10 * px + v11 * py + v12 * pz + v13
        ez = v20 * px + v21 * py + v22 * pz + v23
        d = math.sqrt(ex * ex + ey * ey + ez * ez)
        r = float(radii.get(name, 0.0))
        if ez >= 0 or d <= r:
            continue
        k = 1.0 - min(1.0, 1.01 * r / d)                               # the sphere's nearest point
        c3 = p30 * ex + p31 * ey + p32 * ez + p33
        x = ((p00 * ex + p01 * ey + p02 * ez + p03) / c3 + 1) / 2 * w
        y = (1 - (p10 * ex + p11 * ey + p12 * ez + p13) / c3) / 2 * h
        n2 = p20 * ex * k + p21 * ey * k + p22 * ez * k + p23
        n3 = p30 * ex * k + p31 * ey * k + p32 * ez * k + p33
        if n3 == 0.0:        # the eye within 1 % of the surface: the near point is the eye itself
            n2, n3 = -1.0, 1.0
        if perspective:      # the sphere's angular radius on the image plane
            rad = math.tan(math.asin(min(1.0, r / d))) * p11 * h / 2
        else:
            rad = r * p11 * h / 2
        out[name] = (x, y, rad, d, min(max(n2 / n3, -1.0), 1.0))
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


def _radii(objs):
    """body_radii() of these objects."""
    out = {}
    for name, ob in objs.items():
        g = getattr(ob, "gl_universe", None)
        r = g.radii[0] if g is not None else None
        out[name] = float(r) if r else float(max(ob.dimensions)) / 2.0
    return out


def _orbit_paths(scene, positions):
    """{name: (age, points)} for the bodies in `positions`, shifted so point 0 is the body.  The paths of
    PATH_WINDOW frames are made at once (PathCache.paths: one ephemeris call per body for all of them) and
    kept by (build, frame, scale, focus, span), so playback pays for one frame of a window in about one."""
    g = getattr(scene, "gl_universe", None)
    if getattr(g, "preset", None) != "solar_system":
        return {}
    from ..scene import frame_to_jd
    frame = float(scene.frame_current + scene.frame_subframe)
    span = abs(frame_to_jd(scene, scene.frame_end) - frame_to_jd(scene, scene.frame_start))
    mode, focus = getattr(g, "scale", "compressed"), getattr(g, "focus", "Sun") or "Sun"
    out = {}
    for name, p in positions.items():
        if name == "Stars" or name not in core_bodies.BODY_NAMES:
            continue
        # The Sun about a true-scale focus is no ellipse: its path over the animation.  The Moon
        # gets one sidereal month (over a long animation its precessing loops become a rope).
        span_days = span if name == "Sun" else None
        head = (getattr(g, "build_id", None), mode, focus, span_days, name)
        cached = CACHE.path_frames.get(head + (frame,))
        if cached is None:
            base = math.floor(frame)
            frames = [float(base - base % PATH_WINDOW + i) + (frame - base) for i in range(PATH_WINDOW)]
            try:
                made = CACHE.orbit_paths.paths(name, [frame_to_jd(scene, f) for f in frames], mode=mode, focus=focus,
                                    span_days=span_days)
            except ValueError:                 # a frame of the window beyond the model's range: this one alone
                frames = [frame]
                made = [CACHE.orbit_paths.path(name, frame_to_jd(scene, frame), mode=mode, focus=focus, span_days=span_days)]
            if len(CACHE.path_frames) + len(frames) > _PATH_ENTRIES:
                CACHE.path_frames.clear()
            for f, path in zip(frames, made):
                CACHE.path_frames[head + (f,)] = path
            cached = CACHE.path_frames[head + (frame,)]
        age, pts = cached
        if len(pts):
            out[name] = (age, pts + (np.asarray(p, dtype=np.float64) - pts[0]))
    return out


PATH_WINDOW = 32
_PATH_ENTRIES = 2 * PATH_WINDOW * len(core_bodies.BODY_NAMES)      # two windows: about 12 MB of paths
_FONT_ID = 0


def text_size_fn(font_px):
    """name -> (width, height) px of a label at font_px (blf measures each text once per font and size)."""
    import blf
    fid = _FONT_ID

    def measure(name):
        key = (fid, font_px, name)
        tw = CACHE.label_widths.get(key)
        if tw is None:
            blf.size(fid, font_px)
            tw = CACHE.label_widths[key] = blf.dimensions(fid, name)[0]
        return tw, font_px
    return measure


def _paths_key(scene):
    """What _orbit_paths reads of the scene besides the positions."""
    g = getattr(scene, "gl_universe", None)
    return (getattr(g, "build_id", None), getattr(g, "preset", None), getattr(g, "scale", None),
            getattr(g, "focus", None), scene.frame_current + scene.frame_subframe, scene.frame_start,
            scene.frame_end)


_GEOMETRY_ENTRIES = 8


def _overlay_geometry(scene, s, positions, radii, view, proj, size):
    """(projected bodies, batch of the orbit lines or None, label boxes or None), cached by everything they
    are made of: the settings, the matrices, the size, the bodies' positions and radii, and for orbits the
    build, frame and timeline the paths come from.  The markers are not in it (marker_blocks)."""
    key = (s["orbits"], s["labels"], size, font_px(size), view.tobytes(), proj.tobytes(),
           tuple((n, p, radii.get(n)) for n, p in positions.items()),
           _paths_key(scene) if s["orbits"] else None)
    hit = CACHE.overlay_geometry.get(key)
    if hit is not None:
        return hit
    projected = project_bodies(positions, radii, view, proj, size)
    batch = None
    lines = [(pts, LINE_ALPHA * (1.0 - LINE_FADE * age), body_colour(name))
             for name, (age, pts) in _orbit_paths(scene, positions).items()] if s["orbits"] else []
    if lines:
        pos, color, shape = lines_geometry(lines, view, proj, size)
        if len(pos):                             # line_shader's attributes
            batch = batches.triangles({"pos": _float32(pos), "color": _float32(color), "shape": _float32(shape)})
    layout = label_layout(projected, text_size_fn(font_px(size)), size) if s["labels"] else None
    if len(CACHE.overlay_geometry) >= _GEOMETRY_ENTRIES:
        CACHE.overlay_geometry.clear()
    hit = CACHE.overlay_geometry[key] = (projected, batch, layout)
    return hit


def draw_overlays(scene, positions, view, projection, size, *, encode_srgb, for_render, shown=None):
    """Orbit lines, markers and labels into the bound framebuffer, over the bodies.

    positions: {body name: float64 (3,) world position at this frame}; view, projection:
    float64 4x4; size: (width, height) px.  Uses the bound depth buffer (bodies hide lines and
    markers) without writing it; restores Blender's GPU state.  `for_render` picks the frame's
    visibility over the viewport's (scene.ownership.is_shown, in the scene's first view layer); `shown`: {name: object} of the bodies that
    visibility leaves, when the caller has them (draw_scene).  The geometry and the label layout are
    made once for the same inputs (redraws of a frame reuse them).
    """
    submit = prepare_overlays(scene, positions, view, projection, size, encode_srgb=encode_srgb,
                              for_render=for_render, shown=shown)
    if submit is not None:
        submit()


def prepare_overlays(scene, positions, view, projection, size, *, encode_srgb, for_render, shown=None):
    """draw_overlays' CPU work, done now: returns the call that draws the overlays, or None when none is
    shown.  draw_scene prepares every layer before drawing any."""
    w, h = int(size[0]), int(size[1])
    if w < 1 or h < 1:
        raise ValueError(f"size: width and height must be >= 1, got {size!r}")
    s = settings(scene)
    if panorama_faces:
        s = dict(s, labels=False, markers=False)
    if not (s["orbits"] or s["labels"] or s["markers"]):
        return None
    view = np.asarray(view, dtype=np.float64)
    proj = np.asarray(projection, dtype=np.float64)
    if shown is None:                            # any position but those of the bodies hidden
        from ..scene.ownership import body_objects, shown_bodies
        objs = body_objects(scene)
        hidden = set(objs) - set(shown_bodies(scene, scene.view_layers[0], for_render))
        radii = _radii({n: ob for n, ob in objs.items() if n != "Stars"})
        positions = {n: floats.xyz(p) for n, p in positions.items() if n != "Stars" and n not in hidden}
    else:
        radii = _radii({n: ob for n, ob in shown.items() if n != "Stars"})
        positions = {n: floats.xyz(p) for n, p in positions.items() if n != "Stars" and n in shown}
    batch = layout = None
    if s["orbits"] or s["labels"]:
        _, batch, layout = _overlay_geometry(scene, s, positions, radii, view, proj, (w, h))
    markers = marker_blocks(positions, radii, view, proj, (w, h)) if s["markers"] else ()

    return lambda: draw_prepared(batch, markers, layout, (w, h), encode_srgb=encode_srgb)


def draw_prepared(batch, markers, layout, size, *, encode_srgb, depth_test=True):
    """Draw prepared overlays into the bound framebuffer: the orbit lines' batch (or None), marker_blocks()
    and label_layout() (or None) for a size (width, height) px target; depth_test: the lines and markers
    tested against the bound depth buffer (a panoramic frame has none).  Restores Blender's GPU state."""
    import gpu
    saved = (gpu.state.depth_test_get(), gpu.state.depth_mask_get(), gpu.state.blend_get())
    try:
        gpu.state.depth_mask_set(False)
        gpu.state.face_culling_set("NONE")          # the quads have either winding
        gpu.state.blend_set("ALPHA")
        target = (1.0 if encode_srgb else 0.0, 0.0, 0.0, 0.0)
        gpu.state.depth_test_set("LESS_EQUAL" if depth_test else "NONE")
        if batch is not None:
            shader = line_shader()
            shader.bind()
            shader.uniform_float("target", target)
            batch.draw(shader)
        if markers:
            shader = marker_shader()
            shader.bind()
            shader.uniform_float("target", target)
            slots = _marker_batch(shader)
            for ubo, count in markers:
                shader.uniform_block("markers", ubo)
                slots.draw_range(shader, elem_start=0, elem_count=6 * count)
        if layout is not None:
            gpu.state.depth_test_set("NONE")
            _draw_labels(layout, size)
    finally:
        gpu.state.depth_test_set(saved[0])
        gpu.state.depth_mask_set(saved[1])
        gpu.state.blend_set(saved[2])


def _float32(a):
    return a if a.dtype == np.float32 else a.astype(np.float32)


panorama_faces = False      # True while a panorama's faces are drawn: draw.panorama_overlays draws their labels and markers


def font_px(size):
    """Label size: 12 px at 720 lines, at least 10 px."""
    return max(10, round(size[1] / 60))


MARKER_SLOTS = 16          # bodies per marker draw (marker_types.glsl's arrays)
_CORNERS = ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, -1.0), (1.0, 1.0), (-1.0, 1.0))
_HEAD = struct.Struct("=20f")
_SLOTS = struct.Struct(f"={4 * MARKER_SLOTS}f")


def _marker_head(proj, size):
    """The block's projection (column-major) and viewport, made once per projection and size."""
    key = (proj.tobytes(), size)
    head = CACHE.marker_heads.get(key)
    if head is None:
        if len(CACHE.marker_heads) > 16:
            CACHE.marker_heads.clear()
        rows = proj.tolist()
        head = CACHE.marker_heads[key] = _HEAD.pack(*(v for column in zip(*rows) for v in column), float(size[0]), float(size[1]),
                                        MARKER_RADIUS_PX, 1.0 if rows[3][3] == 0 else 0.0)
    return head


def _marker_eyes(eyes):
    """The block's eye array: the slots past the bodies are zero."""
    if len(eyes) > MARKER_SLOTS:
        raise ValueError(f"eyes: at most {MARKER_SLOTS} bodies, got {len(eyes)}")
    return _SLOTS.pack(*(v for eye in eyes for v in eye), *[0.0] * (4 * (MARKER_SLOTS - len(eyes))))


def _marker_colours(colours):
    """The block's colour array: alpha 1 in the slots that hold a body, the rest zero (no body)."""
    return _SLOTS.pack(*(v for c in colours for v in (c[0], c[1], c[2], 1.0)), *[0.0] * (4 * (MARKER_SLOTS - len(colours))))


def marker_blocks(positions, radii, view, projection, size):
    """[(uniform buffer, bodies in it)] of the markers of these bodies ({name: (x, y, z) world}, {name: radius};
    view, projection float64 4x4 rows), MARKER_SLOTS a buffer.  The buffers are kept and updated in place: draw
    them before the next call."""
    (v00, v01, v02, v03), (v10, v11, v12, v13), (v20, v21, v22, v23) = \
        np.asarray(view, dtype=np.float64).tolist()[:3]
    eyes = []
    for name, pos in positions.items():
        px, py, pz = floats.xyz(pos)
        eyes.append((v00 * px + v01 * py + v02 * pz + v03, v10 * px + v11 * py + v12 * pz + v13,
                     v20 * px + v21 * py + v22 * pz + v23, float(radii.get(name, 0.0))))
    head = _marker_head(np.asarray(projection, dtype=np.float64), size)
    names = tuple(positions)
    out = []
    for chunk, start in enumerate(range(0, len(names), MARKER_SLOTS)):
        part = names[start:start + MARKER_SLOTS]
        colours = CACHE.marker_colours.get(part)
        if colours is None:
            if len(CACHE.marker_colours) > 64:
                CACHE.marker_colours.clear()
            colours = CACHE.marker_colours[part] = _marker_colours([body_colour(n)[:3].tolist() for n in part])
        raw = head + _marker_eyes(eyes[start:start + MARKER_SLOTS]) + colours
        if chunk == len(CACHE.marker_ubos):
            import gpu
            CACHE.marker_ubos.append([gpu.types.GPUUniformBuf(raw), raw])
        elif CACHE.marker_ubos[chunk][1] != raw:
            CACHE.marker_ubos[chunk][0].update(raw)
            CACHE.marker_ubos[chunk][1] = raw
        out.append((CACHE.marker_ubos[chunk][0], len(part)))
    return out


def _marker_batch(shader):
    """MARKER_SLOTS quads of (corner, slot) for marker_shader(), made once (drawn for as many slots as hold a
    body)."""
    batch = CACHE.marker_batches.get(id(shader))
    if batch is None:
        corner = np.array([c for _ in range(MARKER_SLOTS) for c in _CORNERS], dtype=np.float32)
        slot = np.repeat(np.arange(MARKER_SLOTS, dtype=np.float32), len(_CORNERS))[:, None]
        batch = CACHE.marker_batches[id(shader)] = batches.triangles({"corner": corner, "slot": slot})
    return batch


def _draw_labels(layout, size):
    """Draw label_layout()'s boxes with blf."""
    import blf
    import gpu
    from mathutils import Matrix
    w, h = size
    px = font_px(size)
    fid = _FONT_ID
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
