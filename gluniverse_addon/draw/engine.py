"""GL_UNIVERSE: a render engine whose final render is draw_scene() into an offscreen buffer.

`blender -b scene.blend --engine GL_UNIVERSE --render-anim` and bpy.ops.render.render()
produce frames with the report's lighting; farms that drive `blender -b` work unchanged.
"""
import bpy
import numpy as np


def render_pixels(scene, depsgraph, width, height, *, frame=None, samples=None):
    """Linear RGBA float32 pixels (height, width, 4) of the scene's camera view (row 0 = bottom).

    samples: antialiasing samples at the edges (draw.supersample: the frame is shaded once per pixel,
    and once per sample where a silhouette crosses the pixel); default scene.gl_universe.aa_samples.
    A panoramic camera (type 'PANO': the fisheyes and equirectangular, read as Cycles reads them) is drawn
    as cube faces resampled on the GPU (draw.panorama), each face antialiased as a perspective frame.
    """
    import gpu
    from . import antialias, frame_state, gpu_context, panorama, supersample
    gpu_context.ensure()
    cam = scene.camera
    if cam is None:
        raise RuntimeError("GL-Universe: the scene has no camera")
    if frame is None:
        frame = scene.frame_current + scene.frame_subframe
    if samples is None:
        samples = scene.gl_universe.aa_samples
    view = np.linalg.inv(frame_state.camera_world(scene, depsgraph, frame))
    offsets = antialias.offsets_px(samples)
    cam_data = cam.evaluated_get(depsgraph).data
    if panorama.is_panoramic(cam_data):
        lens = panorama.lens_of(cam_data, width, height, (scene.render.pixel_aspect_x, scene.render.pixel_aspect_y))
        return panorama.render(scene, depsgraph, view, lens, width, height, frame=frame, offsets=offsets,
                               clip=(cam_data.clip_start, cam_data.clip_end))
    proj = np.array(cam.evaluated_get(depsgraph).calc_matrix_camera(
        depsgraph, x=width, y=height, scale_x=scene.render.pixel_aspect_x, scale_y=scene.render.pixel_aspect_y),
        dtype=np.float64)
    _, fb, offscreen = supersample.scene_frame(scene, depsgraph, view, proj, width, height, frame=frame,
                                               offsets=offsets)
    try:
        with (fb or offscreen).bind():
            return supersample.read_frame(gpu.state.active_framebuffer_get(), width, height)
    finally:
        if offscreen is not None:
            offscreen.free()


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
