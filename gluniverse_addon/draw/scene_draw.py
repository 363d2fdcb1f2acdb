"""draw_scene(): the one draw routine used by the viewport handler, the render engine and tests.

Camera-relative in float64: every model-view matrix is view @ model formed in float64 on the
CPU from the objects' evaluated world matrices before the cast to float32, so the GPU only
ever sees coordinates measured from the eye.  Normals use the inverse-transpose of the
model-view 3x3, which keeps oblate bodies right.
"""
from __future__ import annotations

import numpy as np

from ..core import lighting as params
from ..scene.ownership import body_objects
from . import batches, frame_state
from .shaders import lit_shader, unlit_shader


def light_dict(scene, sun_world):
    g = scene.gl_universe
    return {"position": sun_world, "ambient": tuple(g.light_ambient), "color": tuple(g.light_color),
            "kc": g.kc, "kl": g.kl, "kq": g.kq, "directional": False}


def material_dict(ob):
    g = ob.gl_universe
    return {"emissive": tuple(g.emissive), "ambient": tuple(g.ambient), "diffuse": tuple(g.diffuse),
            "specular": tuple(g.specular), "shininess": g.shininess}


def _transform_block(model_view, projection, encode_srgb):
    block = np.empty(52, dtype=np.float32)           # column-major mat4 x 3, then a vec4
    block[0:16] = model_view.T.ravel()
    block[16:32] = projection.T.ravel()
    normal = np.eye(4)
    normal[:3, :3] = np.linalg.inv(model_view[:3, :3]).T
    block[32:48] = normal.T.ravel()
    block[48:52] = (1.0 if encode_srgb else 0.0, 0.0, 0.0, 0.0)
    return block


class _Ubos:
    """Uniform buffers reused across draws (update() instead of re-creating)."""
    def __init__(self):
        import gpu
        self.gpu = gpu
        self.cache = {}

    def get(self, key, data):
        ubo = self.cache.get(key)
        if ubo is None:
            ubo = self.cache[key] = self.gpu.types.GPUUniformBuf(data.tobytes())
        else:
            ubo.update(data.tobytes())
        return ubo


_ubos = None


def _shown(ob, for_render):
    return not (ob.hide_render if for_render else ob.hide_viewport)


def draw_scene(scene, depsgraph, view_matrix, projection_matrix, *, encode_srgb=False, for_render=True,
               frame=None):
    """Draw the GL-Universe bodies of `scene` into the bound framebuffer.

    view_matrix: world -> camera (4x4, any sequence of rows); projection_matrix: camera -> clip.
    encode_srgb: True for a display framebuffer, False to write linear light (render files).
    frame: the frame whose exact positions apply (default: the scene's current frame).
    """
    import gpu
    global _ubos
    if _ubos is None:
        _ubos = _Ubos()
    view = np.asarray(view_matrix, dtype=np.float64)
    proj = np.asarray(projection_matrix, dtype=np.float64)
    objs = {n: o for n, o in body_objects(scene).items() if _shown(o, for_render)}
    if frame is None:
        frame = scene.frame_current + scene.frame_subframe
    worlds = frame_state.world_matrices(scene, depsgraph, objs, frame)
    sun_world = worlds["Sun"][:3, 3] if "Sun" in worlds else np.zeros(3)
    # Shade in view space: the eye is the origin and the light sits at view @ sun (float64).
    sun_view = view[:3, :3] @ sun_world + view[:3, 3]
    g = scene.gl_universe
    light_block = params.pack_light(light_dict(scene, sun_view), tuple(g.global_ambient), g.shading_model,
                                    np.zeros(3))
    light_ubo = _ubos.get("light", light_block)

    lit, unlit = lit_shader(), unlit_shader()
    saved = (gpu.state.depth_test_get(), gpu.state.depth_mask_get(), gpu.state.blend_get())
    gpu.state.depth_test_set("LESS_EQUAL")
    gpu.state.depth_mask_set(True)
    gpu.state.blend_set("NONE")
    try:
        stars = objs.get("Stars")
        if stars is not None:
            # The sky at infinity: centred on the eye, rotation only, drawn first without depth.
            model = worlds["Stars"].copy()
            model[:3, 3] = 0.0
            rot_only = np.eye(4)
            rot_only[:3, :3] = view[:3, :3]
            gpu.state.depth_mask_set(False)
            gpu.state.face_culling_set("NONE")
            _draw_body(lit, stars, rot_only @ model, proj, light_ubo, encode_srgb, "stars")
            gpu.state.depth_mask_set(True)
        gpu.state.face_culling_set("BACK")
        for name, ob in objs.items():
            if name == "Stars":
                continue
            mv = view @ worlds[name]
            if name == "Sun":
                g_sun = ob.gl_universe
                s = np.diag([g_sun.core_radius / g_sun.radius] * 3 + [1.0])
                _draw_body(unlit, ob, mv @ s, proj, light_ubo, encode_srgb, name + " core")
                if g_sun.unlit_only:
                    continue
            _draw_body(lit, ob, mv, proj, light_ubo, encode_srgb, name)
    finally:                                  # give Blender back the state it had
        gpu.state.face_culling_set("NONE")
        gpu.state.depth_test_set(saved[0])
        gpu.state.depth_mask_set(saved[1])
        gpu.state.blend_set(saved[2])


def _draw_body(shader, ob, model_view, projection, light_ubo, encode_srgb, key):
    batch = batches.body_batch(shader, ob.data)
    tex = batches.albedo_texture(ob)
    material_ubo = _ubos.get(("material", key), params.pack_material(material_dict(ob)))
    xf_ubo = _ubos.get(("xf", key), _transform_block(model_view, projection, encode_srgb))
    shader.bind()
    shader.uniform_block("light", light_ubo)
    shader.uniform_block("material", material_ubo)
    shader.uniform_block("xf", xf_ubo)
    shader.uniform_sampler("albedo", tex)
    batch.draw(shader)
