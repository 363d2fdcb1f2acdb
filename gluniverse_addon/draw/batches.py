"""GPU batches and textures, built once per mesh / image and reused across frames."""
from __future__ import annotations

import numpy as np

_batches = {}
_textures = {}


def invalidate():
    _batches.clear()
    _textures.clear()


def body_batch(shader, me):
    from gpu_extras.batch import batch_for_shader
    from ..build.mesh import mesh_arrays
    key = (id(shader), me.name, me.as_pointer(), len(me.vertices), len(me.polygons))
    batch = _batches.get(key)
    if batch is None:
        co, nor, uv = mesh_arrays(me)
        wanted = {name for name, _ in shader.attrs_info_get()}   # the compiler drops unused inputs
        data = {k: v for k, v in {"pos": co, "nor": nor, "uv": uv}.items() if k in wanted}
        batch = _batches[key] = batch_for_shader(shader, "TRIS", data)
    return batch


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
