"""GL_UNIVERSE: a render engine whose final render is draw_scene() into an offscreen buffer.

`blender -b scene.blend --engine GL_UNIVERSE --render-anim` and bpy.ops.render.render()
produce frames with the report's lighting; farms that drive `blender -b` work unchanged.
"""
import bpy
import numpy as np


def render_pixels(scene, depsgraph, width, height, *, frame=None, samples=None):
    """Linear RGBA float32 pixels (height, width, 4) of the scene's camera view (row 0 = bottom).

    samples: antialiasing passes (jittered supersampling, draw.antialias); default
    scene.gl_universe.aa_samples.
    """
    import gpu
    from .. import gpu_context
    from . import antialias, frame_state
    from .scene_draw import draw_scene
    gpu_context.ensure()
    cam = scene.camera
    if cam is None:
        raise RuntimeError("GL-Universe: the scene has no camera")
    if frame is None:
        frame = scene.frame_current + scene.frame_subframe
    if samples is None:
        samples = scene.gl_universe.aa_samples
    proj = np.array(cam.evaluated_get(depsgraph).calc_matrix_camera(
        depsgraph, x=width, y=height, scale_x=scene.render.pixel_aspect_x, scale_y=scene.render.pixel_aspect_y),
        dtype=np.float64)
    view = np.linalg.inv(frame_state.camera_world(scene, depsgraph, frame))
    offsets = antialias.offsets_px(samples)
    jittered = len(offsets) > 1
    offscreen = gpu.types.GPUOffScreen(width, height, format="RGBA32F")
    accumulator = gpu.types.GPUOffScreen(width, height, format="RGBA32F") if jittered else None

    def draw(jitter=(0.0, 0.0), **layers):
        with offscreen.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 0.0 if layers.get("sky_layer") is False else 1.0), depth=1.0)
            draw_scene(scene, depsgraph, view, antialias.jitter_projection(proj, jitter), encode_srgb=False,
                       frame=frame, **layers)
    try:
        if not jittered:
            draw()
        else:
            # The bodies and everything in front of the sky, supersampled with premultiplied coverage and
            # averaged on the GPU; then the sky once (its stars are already spread over pixels) and the
            # average laid over it: one readback per frame, one sky pass per frame.
            with accumulator.bind():
                gpu.state.active_framebuffer_get().clear(color=(0.0, 0.0, 0.0, 0.0))
            for dx, dy in offsets:
                draw((2.0 * dx / width, 2.0 * dy / height), sky_layer=False)
                with accumulator.bind():
                    _accumulate(offscreen.texture_color, 1.0 / len(offsets), "ADDITIVE_PREMULT")
            draw(scene_layer=False, overlay_layer=False)
            with offscreen.bind():
                _accumulate(accumulator.texture_color, 1.0, "ALPHA_PREMULT")
        with offscreen.bind():
            buf = gpu.state.active_framebuffer_get().read_color(0, 0, width, height, 4, 0, "FLOAT")
    finally:
        offscreen.free()
        if accumulator is not None:
            accumulator.free()
    buf.dimensions = width * height * 4
    px = np.asarray(buf, dtype=np.float32).reshape(height, width, 4).copy()
    px[..., 3] = 1.0
    return px


_quad = {}


def _accumulate(texture, weight, blend):
    """Draw `texture` times `weight` over the bound framebuffer with `blend` (same size, texel = pixel)."""
    import gpu
    from gpu_extras.batch import batch_for_shader
    from .shaders import accumulate_shader
    shader = accumulate_shader()
    batch = _quad.get("batch")
    if batch is None:
        batch = _quad["batch"] = batch_for_shader(shader, "TRIS", {"pos": [(-1, -1), (3, -1), (-1, 3)]})
    saved = (gpu.state.depth_test_get(), gpu.state.blend_get())
    try:
        gpu.state.depth_test_set("NONE")
        gpu.state.blend_set(blend)
        shader.bind()
        shader.uniform_sampler("pass_frame", texture)
        shader.uniform_float("weight", weight)
        batch.draw(shader)
    finally:
        gpu.state.depth_test_set(saved[0])
        gpu.state.blend_set(saved[1])


class GLU_RE_engine(bpy.types.RenderEngine):
    bl_idname = "GL_UNIVERSE"
    bl_label = "GL-Universe"
    bl_use_gpu_context = True
    bl_use_preview = False

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)

    def render(self, depsgraph):
        scene = depsgraph.scene
        pct = scene.render.resolution_percentage / 100.0
        w = max(1, int(scene.render.resolution_x * pct))
        h = max(1, int(scene.render.resolution_y * pct))
        try:
            px = render_pixels(scene, depsgraph, w, h)
        except Exception as exc:                      # report, never leave a half frame
            self.report({"ERROR"}, f"GL-Universe render failed: {exc}")
            raise
        result = self.begin_result(0, 0, w, h)
        # foreach_set copies the buffer in C (ms); assigning an ndarray to rect converts
        # 3.7 M floats through Python sequences (about 0.5 s at 1280 x 720).
        result.layers[0].passes["Combined"].rect.foreach_set(px.ravel())
        self.end_result(result)


CLASSES = (GLU_RE_engine,)


def register():
    bpy.utils.register_class(GLU_RE_engine)


def unregister():
    bpy.utils.unregister_class(GLU_RE_engine)
