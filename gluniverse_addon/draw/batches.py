"""GPU batches and textures, built once per mesh / image and reused across frames."""
from __future__ import annotations

import numpy as np

_batches = {}
_textures = {}


def invalidate():
    _batches.clear()
    _textures.clear()


def _signature(me):
    """Changes whenever the mesh's geometry does (a user edit, a rebuild)."""
    co = np.empty(len(me.vertices) * 3, dtype=np.float32)
    me.vertices.foreach_get("co", co)
    return len(me.vertices), len(me.loops), hash(co.tobytes())


def body_batch(shader, me):
    """The mesh's batch for `shader`, rebuilt only when the geometry changed.

    Keyed by session_uid, which Blender never reuses within a session (a freed mesh's memory
    address can be, which made address-keyed caches hand out a stale sphere after a rebuild).
    """
    from gpu_extras.batch import batch_for_shader
    from ..scene.mesh import mesh_arrays
    key = (id(shader), me.session_uid)
    signature = _signature(me)
    cached = _batches.get(key)
    if cached is None or cached[0] != signature:
        co, nor, uv = mesh_arrays(me)
        wanted = {name for name, _ in shader.attrs_info_get()}   # the compiler drops unused inputs
        data = {k: v for k, v in {"pos": co, "nor": nor, "uv": uv}.items() if k in wanted}
        cached = _batches[key] = (signature, batch_for_shader(shader, "TRIS", data))
    return cached[1]


def albedo_texture(ob):
    """The object's texture image, or a 1 x 1 texture of its flat colour."""
    import bpy
    import gpu
    image = bpy.data.images.get(ob.get("gl_universe_image", "")) if ob.get("gl_universe_image") else None
    if image is not None:
        return gpu.texture.from_image(image)
    colour = tuple(float(c) for c in ob.get("gl_universe_flat_color", (1.0, 1.0, 1.0)))
    tex = _textures.get(colour)
    if tex is None:
        data = np.array([*colour, 1.0], dtype=np.float32)
        buf = gpu.types.Buffer("FLOAT", 4, data)
        tex = _textures[colour] = gpu.types.GPUTexture((1, 1), format="RGBA32F", data=buf)
    return tex
