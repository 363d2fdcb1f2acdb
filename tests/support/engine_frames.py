"""Frames from Blender's own engines next to the GL_UNIVERSE frame, and the lit-mask comparison.

Body discs are projected here from the evaluated object centres and obj.gl_universe radii
(independent of the renderers); a pixel belongs to the nearest body whose disc covers its centre.
"""
import math
import tempfile
from pathlib import Path

import numpy as np

from .frames import camera

LUMA = np.array([0.2126, 0.7152, 0.0722])     # Rec. 709 weights on linear RGB


def eevee_engine():
    """EEVEE's engine id in this Blender ('BLENDER_EEVEE_NEXT' on 4.2-4.5, 'BLENDER_EEVEE' on 5.0)."""
    import bpy
    items = [e.identifier for e in bpy.types.RenderSettings.bl_rna.properties["engine"].enum_items]
    for name in ("BLENDER_EEVEE_NEXT", "BLENDER_EEVEE"):
        if name in items:
            return name
    raise RuntimeError(f"no EEVEE engine among {items}")


def srgb_to_linear(v):
    v = np.asarray(v, dtype=np.float64)
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4)


def blender_frame(scene, engine, width, height, samples):
    """Render `scene` with `engine`; linear RGB (height, width, 3), row 0 = bottom like gl_frame."""
    import bpy
    from PIL import Image
    r = scene.render
    r.engine = engine
    r.resolution_x, r.resolution_y, r.resolution_percentage = width, height, 100
    r.image_settings.file_format = "PNG"
    r.image_settings.color_mode = "RGB"
    # A one-pixel box filter in both engines, like the GL frame's supersampling (Blender's default
    # 1.5 px Blackman-Harris spreads a body's edge and terminator over the neighbouring pixels).
    r.filter_size = 1.0
    if engine == "CYCLES":
        scene.cycles.pixel_filter_type = "BOX"
        scene.cycles.filter_width = 1.0
        scene.cycles.device = "CPU"
        scene.cycles.samples = samples
        scene.cycles.use_denoising = False
    else:
        scene.eevee.taa_render_samples = samples
    # The render takes animated values from the window's scene as last evaluated there: make
    # `scene` the window's scene and evaluate its frame again, or a non-window scene renders
    # the values of its first evaluated frame.
    window = bpy.context.window
    if window is not None and window.scene != scene:
        window.scene = scene
    scene.frame_set(scene.frame_current, subframe=scene.frame_subframe)
    bpy.ops.render.render(scene=scene.name)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "frame.png"
        bpy.data.images["Render Result"].save_render(str(path), scene=scene)
        pixels = np.asarray(Image.open(path).convert("RGB"), dtype=np.float64) / 255.0
    return srgb_to_linear(pixels[::-1])


def body_labels(scene, width, height, names):
    """(labels (height, width) int, -1 = none; {index: (name, centre_px, radius_px)})."""
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    view, proj = camera(scene, dg, width, height)
    objs = body_objects(scene)
    ys, xs = np.mgrid[0:height, 0:width] + 0.5
    depth = np.full((height, width), np.inf)
    labels = np.full((height, width), -1)
    discs = {}
    for i, name in enumerate(names):
        ob = objs[name].evaluated_get(dg)
        world = np.array([list(r) for r in ob.matrix_world], dtype=np.float64)
        radius = ob.gl_universe.radius * float(np.linalg.norm(world[:3, 0]))
        c = view @ np.append(world[:3, 3], 1.0)
        dist = -c[2]
        if dist <= radius * 1.01:
            continue
        clip = proj @ c
        cx, cy = (clip[0] / clip[3] + 1) * width / 2, (clip[1] / clip[3] + 1) * height / 2
        r_px = proj[1, 1] * height / 2 * radius / math.sqrt(dist * dist - radius * radius)
        inside = (xs - cx) ** 2 + (ys - cy) ** 2 <= r_px ** 2
        nearer = inside & (dist < depth)
        depth[nearer], labels[nearer] = dist, i
        discs[i] = (name, (cx, cy), r_px)
    return labels, discs


def gl_frames(scene, width, height):
    """(GL frame, GL frame with the Sun's light colour set to 0): the second holds only the terms
    that do not depend on the light direction (emissive, global and light ambient). The Earth's
    atmosphere stays as the scene has it: EEVEE and Cycles draw it too (the "Earth Atmosphere" shell)."""
    from .frames import gl_frame
    g = scene.gl_universe
    full = gl_frame(scene, width, height)
    saved = tuple(g.light_color)
    g.light_color = (0.0, 0.0, 0.0)
    try:
        ambient = gl_frame(scene, width, height)
    finally:
        g.light_color = saved
    return full, ambient


def compare(gl, gl_ambient, other, scene, names, *, min_radius_px=3.0, lit_factor=2.0, floor=1e-3):
    """Per body: {name: (iou, brightness ratio other/gl, lit pixels in gl)}.

    A body's lit mask: pixels at least 1 px inside its visible disc whose linear luminance exceeds
    lit_factor times the GL ambient-only luminance there (plus `floor`), i.e. where the Sun's
    direct light is at least as bright as the ambient terms; the same per-pixel threshold is used
    for both frames. The ratio compares mean luminance over each frame's own lit mask. Emissive
    bodies (the Sun) have no lit mask: iou is None and the ratio is over the whole inner disc.
    """
    h, w = gl.shape[:2]
    labels, discs = body_labels(scene, w, h, names)
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    lum_gl, lum_other = gl[..., :3] @ LUMA, other[..., :3] @ LUMA
    threshold = lit_factor * (gl_ambient[..., :3] @ LUMA) + floor
    from gluniverse_addon.scene import body_objects
    objs = body_objects(scene)
    out = {}
    for i, (name, (cx, cy), r_px) in discs.items():
        if r_px < min_radius_px:
            continue
        core = (labels == i) & ((xs - cx) ** 2 + (ys - cy) ** 2 <= (r_px - 1.0) ** 2)
        if core.sum() < 8:
            continue
        if objs[name].gl_universe.role == "SUN":
            out[name] = (None, float(lum_other[core].mean() / lum_gl[core].mean()), int(core.sum()))
            continue
        a, b = core & (lum_gl > threshold), core & (lum_other > threshold)
        union = (a | b).sum()
        if union == 0:
            continue
        iou = (a & b).sum() / union
        ratio = (lum_other[b].mean() / lum_gl[a].mean()) if a.any() and b.any() else 0.0
        out[name] = (float(iou), float(ratio), int(a.sum()))
    return out
