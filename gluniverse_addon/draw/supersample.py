"""Edge-masked supersampling: the frame shaded once per pixel, and again per sample only at the edges.

Jittered supersampling pays a full draw per sample, though the samples of a pixel differ only where
it straddles an edge: a body's silhouette, or the rings' (everything else the layer holds is smooth
at pixel scale: the terminator, the eclipse penumbrae, the atmosphere, the glare; textures are
mipmapped; the overlays antialias themselves).  So:

1. the first pass draws the layer in front of the sky (bodies, terms, overlays) at every pixel,
   unjittered (the pixel centre);
2. the edge mask marks the pixels within a margin of each body's outline, found analytically: the
   pixel ray's closest approach to the body's ellipsoid, in the body's unit-sphere space, against
   [the mesh's inner radius, 1] widened by a pixel's footprint (``MARGIN_PX``: the samples lie within
   0.71 px of the centre), and the rings' area (their gaps and the planet's shadow on them are sharp);
3. one pass per sample offset (draw.antialias.offsets_px, stratified, mean zero) clears depth to 0,
   opens the mask's pixels at depth 1 (the early depth test then skips the fragment work everywhere
   else) and draws the jittered layer; its edge pixels are added up on the GPU;
4. the resolve keeps the first pass outside the mask and the average of the jittered passes inside.

At the edge pixels the result is the jittered average of antialias.render_supersampled, elsewhere the
one-sample frame at the same (centred) position; bodies smaller than the margin are marked whole, so
none is lost however small.
"""
from __future__ import annotations

import numpy as np

from . import mesh_bounds
from .cache import gpu_cached
from .shader_source import source

MARGIN_PX = 1.25          # samples lie within 0.71 px of the pixel centre; the rest is slack
def _pixel_footprint(proj, width, height):
    """(constant, per unit of depth) size of a pixel in view units: ortho and perspective cameras."""
    p = np.asarray(proj, dtype=np.float64)
    per_ndc = max(2.0 / (abs(p[0, 0]) * width), 2.0 / (abs(p[1, 1]) * height))
    return (per_ndc, 0.0) if abs(p[3, 3]) > 0.5 else (0.0, per_ndc)


def _unproject(inv_proj, ndc_xy, z):
    pts = np.concatenate([ndc_xy, np.full((len(ndc_xy), 1), z), np.ones((len(ndc_xy), 1))], axis=1) @ inv_proj.T
    return pts[:, :3] / pts[:, 3:]


def _screen_box(corners_view, proj, width, height, near_z):
    """NDC box (x0, y0, x1, y1) of the convex hull of view-space points, clipped to the part in front of the
    near plane and widened by the margin, and whether the points straddle that plane; (None, False) off
    screen or all behind it.  The clipped hull's vertices lie among the points in front and the crossings
    of the segments between a point in front and one behind."""
    behind = corners_view[:, 2] > near_z
    if np.all(behind):
        return None, False
    pts = corners_view[~behind]
    if np.any(behind):
        a = pts[:, None, :]
        b = corners_view[behind][None, :, :]
        t = (near_z - a[..., 2]) / (b[..., 2] - a[..., 2])
        cut = (a + (b - a) * t[..., None]).reshape(-1, 3)
        cut[:, 2] = near_z
        pts = np.concatenate([pts, cut])
    clip = np.concatenate([pts, np.ones((len(pts), 1))], axis=1) @ np.asarray(proj).T
    ndc = clip[:, :2] / clip[:, 3:]
    pad = 2.0 * (MARGIN_PX + 1.0) / np.array([width, height])
    lo = np.maximum(ndc.min(axis=0) - pad, -1.0)
    hi = np.minimum(ndc.max(axis=0) + pad, 1.0)
    if np.any(lo >= hi):
        return None, False
    return (lo[0], lo[1], hi[0], hi[1]), bool(np.any(behind))


def _touches_near_plane(centre, extent, inv_proj, near_z):
    """True when a sphere (view space) reaches the near plane's rectangle: the plane then cuts the body in
    the frame and the cut is an edge the silhouette test does not see."""
    rect = _unproject(inv_proj, np.array([[-1.0, -1.0], [1.0, 1.0]]), -1.0)
    lo, hi = rect.min(axis=0), rect.max(axis=0)
    nearest = np.array([min(max(centre[0], lo[0]), hi[0]), min(max(centre[1], lo[1]), hi[1]), near_z])
    return float(np.linalg.norm(centre - nearest)) < extent


def _near_z(inv_proj):
    """View-space z of the near plane on the axis (negative: the camera looks down -z)."""
    return float(_unproject(inv_proj, np.zeros((1, 2)), -1.0)[0, 2])


_CUBE = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=np.float64)
_SQUARE = np.array([[x, y, 0.0, 1.0] for x in (-1, 1) for y in (-1, 1)], dtype=np.float64)
_CUBE.setflags(write=False)
_SQUARE.setflags(write=False)


def edge_quads(bodies, rings, proj, width, height):
    """Vertices of the mask's boxes, {attribute: (6 k, n) float32}, or None when none is on screen.

    bodies: [(A, inner)]: A (4, 4) view-space matrix taking the unit sphere to the body's ellipsoid (its
    model-view times the radii), inner the mesh's inner radius there (mesh_bounds.inner_radius); rings: [(A, inner)]:
    A taking the unit disc of the plane z = 0 to the rings' outer edge, inner the inner edge's radius
    there; proj: camera -> clip (rows), unjittered.  A body the near plane cuts inside the frame is marked
    whole (the whole frame); one that only reaches behind the plane beside the frame gets the box of its part
    in front (a cube face's view of the bodies around it).
    """
    inv_proj = np.linalg.inv(np.asarray(proj, dtype=np.float64))
    near_z = _near_z(inv_proj)
    fp_const, fp_depth = _pixel_footprint(proj, width, height)
    boxes = []
    for a4, inner in bodies:
        a, c = a4[:3, :3], a4[:3, 3]
        sv = np.linalg.svd(a, compute_uv=False)
        if not sv[-1] > 0.0:
            continue
        extent = sv[0] + (MARGIN_PX + 1.0) * (fp_const + fp_depth * max(-c[2], 0.0))
        box, straddles = _screen_box(c + extent * _CUBE, proj, width, height, near_z)
        whole = straddles and _touches_near_plane(c, extent, inv_proj, near_z)
        if whole:
            box = (-1.0, -1.0, 1.0, 1.0)
        if box is not None:
            scale = MARGIN_PX / sv[-1]                  # a pixel footprint in unit-sphere units, at least
            boxes.append((box, np.linalg.inv(a), c, (inner, scale * fp_const, scale * fp_depth, float(whole))))
    for a4, inner in rings:
        a = a4[:3, :3]
        c = a4[:3, 3]
        box, _ = _screen_box((_SQUARE @ a4.T)[:, :3], proj, width, height, near_z)
        if box is not None:
            scale = MARGIN_PX / np.linalg.svd(a[:, :2], compute_uv=False)[-1]
            boxes.append((box, np.linalg.inv(a), c, (inner, scale * fp_const, scale * fp_depth, 2.0)))
    if not boxes:
        return None
    pos, ray_o, ray_d, band = [], [], [], []
    for (x0, y0, x1, y1), a_inv, c, b in boxes:
        quad = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y0], [x1, y1], [x0, y1]], dtype=np.float64)
        o = _unproject(inv_proj, quad, -1.0)
        d = _unproject(inv_proj, quad, 1.0) - o
        pos.append(quad)
        ray_o.append(np.concatenate([(o - c) @ a_inv.T, o[:, 2:3]], axis=1))
        ray_d.append(np.concatenate([d @ a_inv.T, d[:, 2:3]], axis=1))
        band.append(np.tile(b, (6, 1)))
    return {k: np.concatenate(v).astype(np.float32) for k, v in
            (("pos", pos), ("ray_o", ray_o), ("ray_d", ray_d), ("band", band))}


def scene_quads(scene, depsgraph, view, proj, width, height, frame):
    """edge_quads() of what draw_scene draws for a render at `frame` (view: world -> camera, float64)."""
    from ..scene.ownership import shown_bodies
    from . import frame_state, terms
    objs = shown_bodies(scene, depsgraph.view_layer, True)
    worlds = frame_state.world_matrices(scene, depsgraph, objs, frame)
    bodies, rings = frame_edges(objs, worlds, view, with_rings=terms.wanted(scene) and scene.gl_universe.show_rings)
    return edge_quads(bodies, rings, proj, width, height)


def frame_edges(objs, worlds, view, *, with_rings):
    """edge_quads()' bodies and rings for the bodies `objs` at world matrices `worlds` (draw_scene's)."""
    from ..core import rings as core_rings
    view = np.asarray(view, dtype=np.float64)
    bodies, rings = [], []
    for name, ob in objs.items():
        if name == "Stars":
            continue                                  # the sky sphere around the eye has no outline
        g = ob.gl_universe
        mv = view @ np.asarray(worlds[name], dtype=np.float64).reshape(4, 4)
        if name == "Sun" and g.unlit_only:
            mv[:3, :3] *= g.core_radius / g.radius
        inner, outer = mesh_bounds.inner_radius(ob.data, tuple(g.radii))
        a = mv.copy()
        a[:3, :3] = mv[:3, :3] * (np.asarray(g.radii, dtype=np.float64) * max(outer, 1.0))
        bodies.append((a, inner / max(outer, 1.0)))
    saturn = objs.get("Saturn")
    if with_rings and saturn is not None:
        g = saturn.gl_universe
        _, _, r_in, r_out = core_rings.radii_km()
        r_out *= g.radii[0] / g.true_radii_km[0]
        world = np.asarray(worlds["Saturn"], dtype=np.float64).reshape(4, 4)
        rings.append((view @ world @ np.diag([r_out, r_out, r_out, 1.0]), r_in / core_rings.radii_km()[3]))
    return bodies, rings


def mask_pixels(quads, width, height):
    """The edge mask of `quads` as a bool (height, width) array, row 0 at the bottom (for checks)."""
    import gpu
    from gpu_extras.batch import batch_for_shader
    tex = gpu.types.GPUTexture((width, height), format="R8")
    fb = gpu.types.GPUFrameBuffer(color_slots=tex)
    with fb.bind():
        fb.clear(color=(0.0, 0.0, 0.0, 0.0))
        if quads is not None:
            _state("NONE", False, "NONE")
            _draw(mask_shader(), batch_for_shader(mask_shader(), "TRIS", quads), value=1.0)
        buf = fb.read_color(0, 0, width, height, 1, 0, "FLOAT")
    buf.dimensions = width * height
    return np.asarray(buf, dtype=np.float32).reshape(height, width) > 0.5


# ----------------------------------------------------------------------------- shaders

@gpu_cached
def mask_shader():
    import gpu
    info = gpu.types.GPUShaderCreateInfo()
    for i, (kind, name) in enumerate((("VEC2", "pos"), ("VEC4", "ray_o"), ("VEC4", "ray_d"), ("VEC4", "band"))):
        info.vertex_in(i, kind, name)
    iface = gpu.types.GPUStageInterfaceInfo("glu_edge_iface")
    iface.smooth("VEC4", "v_ray_o")
    iface.smooth("VEC4", "v_ray_d")
    iface.flat("VEC4", "v_band")
    info.vertex_out(iface)
    info.push_constant("FLOAT", "value")
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("edge_mask_vert.glsl"))
    info.fragment_source(source("edge_mask_frag.glsl"))
    return gpu.shader.create_from_info(info)


def screen_shader(fragment, samplers, *, push=(), block=None):
    """A full-screen pass (blit_vert.glsl) of `fragment` with float 2D `samplers`, push constants `push`
    [(type, name)] and optionally one uniform block (typedef file, struct name, block name)."""
    import gpu
    info = gpu.types.GPUShaderCreateInfo()
    if block is not None:
        info.typedef_source(source(block[0]))
        info.uniform_buf(0, block[1], block[2])
    for i, name in enumerate(samplers):
        info.sampler(i, "FLOAT_2D", name)
    for kind, name in push:
        info.push_constant(kind, name)
    info.vertex_in(0, "VEC2", "pos")
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("blit_vert.glsl"))
    info.fragment_source(source(fragment))
    return gpu.shader.create_from_info(info)


@gpu_cached
def sum_shader():
    return screen_shader("edge_sum_frag.glsl", ("edge_mask", "pass_frame"))


@gpu_cached
def resolve_shader():
    return screen_shader("edge_resolve_frag.glsl", ("edge_mask", "pass_sum", "sky"), push=(("FLOAT", "weight"),))


@gpu_cached
def copy_shader():
    return screen_shader("edge_copy_frag.glsl", ("source_frame",))


@gpu_cached
def zero_shader():
    return screen_shader("edge_zero_frag.glsl", ())


def disjoint_rects(quads, width, height):
    """Non-overlapping pixel rectangles (x0, y0, x1, y1) covering the union of the quads' boxes (a pass
    drawn over them touches each pixel once), merged along rows."""
    pos = quads["pos"].reshape(-1, 6, 2).astype(np.float64)
    lo, hi = pos.min(axis=1), pos.max(axis=1)
    px0 = np.clip(np.floor((lo[:, 0] + 1) * 0.5 * width), 0, width).astype(int)
    px1 = np.clip(np.ceil((hi[:, 0] + 1) * 0.5 * width), 0, width).astype(int)
    py0 = np.clip(np.floor((lo[:, 1] + 1) * 0.5 * height), 0, height).astype(int)
    py1 = np.clip(np.ceil((hi[:, 1] + 1) * 0.5 * height), 0, height).astype(int)
    xs = np.unique(np.concatenate([px0, px1]))
    ys = np.unique(np.concatenate([py0, py1]))
    cover = np.zeros((len(ys) - 1, len(xs) - 1), dtype=bool)
    for a, b, c, d in zip(px0, px1, py0, py1):
        cover[np.searchsorted(ys, c):np.searchsorted(ys, d), np.searchsorted(xs, a):np.searchsorted(xs, b)] = True
    rects = []
    for j, row in enumerate(cover):
        i = 0
        while i < len(row):
            if row[i]:
                k = i
                while k < len(row) and row[k]:
                    k += 1
                rects.append((xs[i], ys[j], xs[k], ys[j + 1]))
                i = k
            else:
                i += 1
    return rects


def _rect_triangles(rects, width, height):
    out = []
    for x0, y0, x1, y1 in rects:
        a, b = 2.0 * x0 / width - 1.0, 2.0 * x1 / width - 1.0
        c, d = 2.0 * y0 / height - 1.0, 2.0 * y1 / height - 1.0
        out += [(a, c), (b, c), (b, d), (a, c), (b, d), (a, d)]
    return np.array(out, dtype=np.float32)


def _draw(shader, batch, samplers=(), *, weight=None, value=None):
    shader.bind()
    for name, tex in samplers:
        shader.uniform_sampler(name, tex)
    if weight is not None:
        shader.uniform_float("weight", weight)
    if value is not None:
        shader.uniform_float("value", value)
    batch.draw(shader)


# ----------------------------------------------------------------------------- the passes

def render_texture(draw_layers, quads, width, height, offsets):
    """(texture, framebuffer) of the supersampled frame, RGBA32F, linear, left on the GPU (the panorama's
    faces are resampled from there).

    draw_layers(jitter_ndc_xy, sky=..., scene_layer=..., overlays=...) draws those layers of the frame into
    the bound framebuffer; quads: edge_quads() of the frame (None: no edges on screen); offsets: the
    (n, 2) sub-pixel offsets of the edge passes (draw.antialias.offsets_px).

    The frame is drawn as the one-sample frame is (the sky, then the bodies and overlays over it); the edge
    pixels are then replaced by the jittered average over a copy of the sky taken before the bodies.  Only
    the frame's clear, the sky and the first pass touch every pixel; the rest runs over the edge boxes
    (disjoint_rects) or, by the early depth test, over the edge pixels alone.
    """
    import gpu
    from gpu_extras.batch import batch_for_shader
    T, FB = gpu.types.GPUTexture, gpu.types.GPUFrameBuffer
    frame = T((width, height), format="RGBA32F")
    depth = T((width, height), format="DEPTH_COMPONENT32F")
    frame_fb = FB(depth_slot=depth, color_slots=frame)
    saved = (gpu.state.depth_test_get(), gpu.state.depth_mask_get(), gpu.state.blend_get())
    try:
        with frame_fb.bind():
            frame_fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            draw_layers((0.0, 0.0), sky=True, scene_layer=False, overlays=False)
        if quads is not None:
            _edges(draw_layers, quads, width, height, offsets, frame, frame_fb, batch_for_shader)
        else:
            with frame_fb.bind():
                draw_layers((0.0, 0.0), sky=False, scene_layer=True, overlays=True)
    finally:
        gpu.state.depth_test_set(saved[0])
        gpu.state.depth_mask_set(saved[1])
        gpu.state.blend_set(saved[2])
    return frame, frame_fb


def scene_frame(scene, depsgraph, view, proj, width, height, *, frame, offsets, for_render=True):
    """The scene drawn with `view` / `proj` (rows) into a new width x height RGBA32F frame, linear, left on
    the GPU: (texture, framebuffer or None, offscreen or None).  With several `offsets` the edge-masked
    supersampling (render_texture: its framebuffer comes back); with one, a plain pass into an offscreen,
    which the caller frees.  for_render: draw_scene's (the viewport passes False and one offset)."""
    import gpu
    from . import antialias
    from .scene_draw import draw_scene
    if len(offsets) > 1:
        def draw_layers(jitter, *, sky, scene_layer, overlays):
            draw_scene(scene, depsgraph, view, antialias.jitter_projection(proj, jitter), encode_srgb=False,
                       for_render=for_render, frame=frame, sky_layer=sky, scene_layer=scene_layer,
                       overlay_layer=overlays)
        quads = scene_quads(scene, depsgraph, view, proj, width, height, frame)
        texture, fb = render_texture(draw_layers, quads, width, height, offsets)
        return texture, fb, None
    off = gpu.types.GPUOffScreen(width, height, format="RGBA32F")
    with off.bind():
        fb = gpu.state.active_framebuffer_get()
        fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
        draw_scene(scene, depsgraph, view, proj, encode_srgb=False, for_render=for_render, frame=frame)
    return off.texture_color, None, off


def read_frame(fb, width, height):
    """The bound framebuffer `fb` as linear float32 (height, width, 4), row 0 at the bottom, alpha 1."""
    buf = fb.read_color(0, 0, width, height, 4, 0, "FLOAT")
    buf.dimensions = width * height * 4
    px = np.asarray(buf, dtype=np.float32).reshape(height, width, 4).copy()
    px[..., 3] = 1.0
    return px


def _state(depth_test, depth_write, blend):
    import gpu
    gpu.state.depth_test_set(depth_test)
    gpu.state.depth_mask_set(depth_write)
    gpu.state.blend_set(blend)


def _edges(draw_layers, quads, width, height, offsets, frame, frame_fb, batch_for_shader):
    """The first pass over the sky in `frame`, then the jittered edge passes, resolved into `frame`."""
    import gpu
    T, FB = gpu.types.GPUTexture, gpu.types.GPUFrameBuffer
    mask_tex = T((width, height), format="R8")
    sky = T((width, height), format="RGBA32F")
    extra = T((width, height), format="RGBA32F")
    extra_depth = T((width, height), format="DEPTH_COMPONENT32F")
    total = T((width, height), format="RGBA32F")
    mask_fb, sky_fb, total_fb = FB(color_slots=mask_tex), FB(color_slots=sky), FB(color_slots=total)
    extra_fb = FB(depth_slot=extra_depth, color_slots=extra)
    mask = mask_shader()
    boxes = batch_for_shader(mask, "TRIS", quads)
    rects = batch_for_shader(copy_shader(), "TRIS",
                             {"pos": _rect_triangles(disjoint_rects(quads, width, height), width, height)})
    _state("NONE", False, "NONE")
    with mask_fb.bind():
        mask_fb.clear(color=(0.0, 0.0, 0.0, 0.0))
        _draw(mask, boxes, value=1.0)
    with sky_fb.bind():
        _draw(copy_shader(), rects, (("source_frame", frame),))
    with total_fb.bind():
        _draw(zero_shader(), rects)
    with frame_fb.bind():
        draw_layers((0.0, 0.0), sky=False, scene_layer=True, overlays=True)
    with extra_fb.bind():
        extra_fb.clear(depth=0.0)
    for dx, dy in offsets:
        with extra_fb.bind():
            # Depth 0 hides the pass but at the edge pixels, opened at depth 1 (their colour cleared).
            _state("ALWAYS", True, "NONE")
            _draw(mask, boxes, value=0.0)
            draw_layers((2.0 * dx / width, 2.0 * dy / height), sky=False, scene_layer=True, overlays=True)
        with total_fb.bind():
            _state("NONE", False, "ADDITIVE_PREMULT")
            _draw(sum_shader(), rects, (("edge_mask", mask_tex), ("pass_frame", extra)))
    with frame_fb.bind():
        _state("NONE", False, "NONE")
        _draw(resolve_shader(), rects, (("edge_mask", mask_tex), ("pass_sum", total), ("sky", sky)),
              weight=1.0 / len(offsets))
