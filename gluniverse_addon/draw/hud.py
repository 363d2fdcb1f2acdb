"""The date overlay (HUD): the frame's UTC date and time and the scene's settings, bottom left, in blf.

Text and spacing scale with the frame's height (font_px), so one layout reads at 320 x 180 and at 4K.
Rendered frames get it composited onto their pixels (render.hud); the viewport draws it with blf on top
of GL-Universe's drawing when scene.gl_universe.show_hud is on.
"""
import contextlib

import numpy as np

ITEMS = ("date", "time", "scale", "days", "focus")
DEFAULT_ITEMS = "date,time"
BACKDROP = 0.45                    # what the box behind the text keeps of the picture
_FONT = 0


def parse_items(text):
    """'date,time,focus' -> ('date', 'time', 'focus'); ValueError naming the allowed items."""
    items = tuple(dict.fromkeys(s.strip().lower() for s in str(text).split(",") if s.strip()))
    bad = [s for s in items if s not in ITEMS]
    if bad or not items:
        raise ValueError(f"{','.join(bad) or repr(text)} is not a comma list of {', '.join(ITEMS)}")
    return items


def focus_body(scene):
    """The body the camera follows (its parent's anchor), else the scale's centre body."""
    cam = scene.camera
    parent = cam.parent if cam is not None else None
    g = getattr(parent, "gl_universe", None)
    if g is not None and g.role == "SYSTEM" and g.body:
        return g.body
    return scene.gl_universe.focus or "Sun"


def _days(dpf):
    if dpf >= 0.5:
        return f"{dpf:.4g} day{'' if dpf == 1 else 's'}/frame"
    seconds = dpf * 86400.0
    for unit, size in (("h", 3600.0), ("min", 60.0), ("s", 1.0)):
        if seconds >= size:
            return f"{seconds / size:.4g} {unit}/frame"
    return f"{seconds:.3g} s/frame"


def hud_lines(scene, frame, items):
    """The overlay's lines for `frame`: date and time together on the first line (UTC), then the rest."""
    from ..core import timescale
    from ..scene import frame_to_jd
    g = scene.gl_universe
    lines, when = [], []
    dated = g.preset == "solar_system"
    if dated and ("date" in items or "time" in items):
        iso = timescale.jd_tdb_to_iso(frame_to_jd(scene, frame))
        if "date" in items:
            when.append(iso[:10])
        if "time" in items:
            when.append(iso[11:19] + " UTC")
    elif "date" in items or "time" in items:
        when.append(f"frame {int(frame)}")               # the 2016 scenes have no date
    if when:
        lines.append(" ".join(when))
    if "scale" in items:
        lines.append(f"scale {g.scale}")
    if "days" in items:
        lines.append(_days(g.days_per_frame) if dated else f"{scene.render.fps} fps real time")
    if "focus" in items:
        lines.append(f"focus {focus_body(scene)}")
    return lines


def font_px(height):
    return max(9, round(0.03 * height))


def layout(lines, height):
    """(font px, margin px, line step px, [(x, baseline y) per line]) with y up from the bottom."""
    px = font_px(height)
    margin, step = round(0.8 * px), round(1.35 * px)
    base = margin + round(0.25 * px)
    return px, margin, step, [(margin, base + step * (len(lines) - 1 - i)) for i in range(len(lines))]


def box(lines, height):
    """(x0, y0, x1, y1) px, y up, of the backdrop behind the text: the text's extent plus a margin."""
    import blf
    px, margin, step, places = layout(lines, height)
    blf.size(_FONT, px)
    width = max((blf.dimensions(_FONT, t)[0] for t in lines), default=0)
    pad = round(0.4 * px)
    return (margin - pad, margin - pad, margin + round(width) + pad, margin + step * len(lines) + pad)


@contextlib.contextmanager
def _pixel_space(target, origin):
    """Matrices that put frame pixel (x, y) at (x, y) - origin of the bound `target` = (w, h) px."""
    import gpu
    from mathutils import Matrix
    tw, th = target
    with gpu.matrix.push_pop(), gpu.matrix.push_pop_projection():
        gpu.matrix.load_identity()
        gpu.matrix.load_projection_matrix(Matrix(((2 / tw, 0, 0, -1 - 2 * origin[0] / tw),
                                                  (0, 2 / th, 0, -1 - 2 * origin[1] / th),
                                                  (0, 0, -1, 0), (0, 0, 0, 1))))
        yield


def draw_text(lines, height, target, origin=(0, 0), colour=(1.0, 1.0, 1.0, 1.0)):
    """Draw the lines with blf as they fall in a frame `height` px high, into the bound `target` =
    (w, h) px whose bottom-left pixel is the frame's `origin` (the whole frame: (0, 0))."""
    import blf
    px, _, _, places = layout(lines, height)
    with _pixel_space(target, origin):
        blf.size(_FONT, px)
        blf.color(_FONT, *colour)
        for text, (x, y) in zip(lines, places):
            blf.position(_FONT, x, y, 0)
            blf.draw(_FONT, text)


def draw_backdrop(lines, height, target):
    """Dim the box behind the lines (alpha blending must be on): the viewport's twin of the composite."""
    import gpu
    from gpu_extras.batch import batch_for_shader
    x0, y0, x1, y1 = box(lines, height)
    shader = gpu.shader.from_builtin("UNIFORM_COLOR")
    batch = batch_for_shader(shader, "TRI_FAN", {"pos": [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]})
    with _pixel_space(target, (0, 0)):
        shader.bind()
        shader.uniform_float("color", (0.0, 0.0, 0.0, 1.0 - BACKDROP))
        batch.draw(shader)


def coverage(lines, width, height):
    """(x0, y0, text coverage (h, w) float32 in [0, 1], row 0 at the bottom) over the lines' backdrop
    box in a width x height frame, drawn white on black in an offscreen of the box's size and read
    back; None without lines or when the box misses the frame."""
    import gpu
    if not lines:
        return None
    x0, y0, x1, y1 = box(lines, height)
    x0, y0, x1, y1 = max(0, x0), max(0, y0), min(width, x1), min(height, y1)
    if x1 <= x0 or y1 <= y0:
        return None
    bw, bh = x1 - x0, y1 - y0
    off = gpu.types.GPUOffScreen(bw, bh, format="RGBA16F")
    try:
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 0.0))
            gpu.state.blend_set("ALPHA")
            draw_text(lines, height, (bw, bh), (x0, y0))
            gpu.state.blend_set("NONE")
            buf = fb.read_color(0, 0, bw, bh, 4, 0, "FLOAT")
            buf.dimensions = bw * bh * 4
            cov = np.asarray(buf, dtype=np.float32).reshape(bh, bw, 4)[..., 0].copy()
    finally:
        off.free()
    return x0, y0, np.clip(cov, 0.0, 1.0)
