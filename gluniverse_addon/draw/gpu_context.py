"""The one way GL-Universe gets a GPU context, also in `blender --background`.

Blender's gpu module refuses to draw in background mode until a GPU context
exists.  A RenderEngine with ``bl_use_gpu_context = True`` is given one for its
render() call, and the context stays usable afterwards.  ensure() renders a
4 x 4 frame through such an engine in a throw-away scene, once per process.
"""
from __future__ import annotations

_ready = False
_BOOTSTRAP_NAME = "GL-Universe GPU bootstrap"


def available() -> bool:
    """True when gpu drawing works now."""
    import bpy  # noqa: F401  (the gpu module exists only once bpy is loaded)
    import gpu
    try:
        gpu.platform.backend_type_get()
        gpu.types.GPUOffScreen(1, 1).free()
    except SystemError:
        return False
    return True


def ensure() -> None:
    """Make gpu drawing available; raise RuntimeError with the reason if it cannot be."""
    global _ready
    if _ready:
        return
    if not available():
        _bootstrap()
        if not available():
            raise RuntimeError("GL-Universe: no GPU context could be created "
                               "(is an OpenGL 4.3 driver such as Mesa llvmpipe installed?)")
    _ready = True


def _bootstrap():
    import bpy

    class GLU_RE_gpu_bootstrap(bpy.types.RenderEngine):
        bl_idname = "GLU_GPU_BOOTSTRAP"
        bl_label = "GL-Universe GPU bootstrap"
        bl_use_gpu_context = True

        def render(self, depsgraph):
            pass

    bpy.utils.register_class(GLU_RE_gpu_bootstrap)
    scene = bpy.data.scenes.new(_BOOTSTRAP_NAME)
    cam_data = bpy.data.cameras.new(_BOOTSTRAP_NAME)
    cam = bpy.data.objects.new(_BOOTSTRAP_NAME, cam_data)
    try:
        scene.collection.objects.link(cam)
        scene.camera = cam
        scene.render.engine = GLU_RE_gpu_bootstrap.bl_idname
        scene.render.resolution_x = scene.render.resolution_y = 4
        scene.render.resolution_percentage = 100
        bpy.ops.render.render(scene=scene.name)
    finally:
        bpy.data.objects.remove(cam)
        bpy.data.cameras.remove(cam_data)
        bpy.data.scenes.remove(scene)
        bpy.utils.unregister_class(GLU_RE_gpu_bootstrap)
