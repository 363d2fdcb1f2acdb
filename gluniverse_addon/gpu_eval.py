"""Runs shaders/lighting.glsl on arbitrary samples and returns what the GPU computed.

shade() has the signature and meaning of glsl_reference.lighting.shade().  Each
sample is one pixel of an RGBA32F offscreen buffer; its inputs come from three
RGBA32F textures.  Positions are made camera-relative in float64 on the CPU
(P - eye, light - eye) before they are cast to float32, so solar-system
coordinates shade as accurately as coordinates near the origin.
"""
from __future__ import annotations

import numpy as np

from .core import lighting as params

MAX_WIDTH = 2048
MAX_SAMPLES = MAX_WIDTH * 2048


def _texture(rows, width, height):
    import gpu
    data = np.zeros((width * height, 4), dtype=np.float32)
    data[: rows.shape[0], :3] = rows
    buf = gpu.types.Buffer("FLOAT", data.size, data.ravel())
    return gpu.types.GPUTexture((width, height), format="RGBA32F", data=buf)


def shade(P, N, T, *, eye, light, material, global_ambient, model="blinn"):
    """GPU colour of each sample, (n, 3) float64 (float32 values), linear RGB, unclamped."""
    P, N, T = params.check_samples(P, N, T)
    n = P.shape[0]
    light_block = params.pack_light(light, global_ambient, model, eye)
    material_block = params.pack_material(material)
    eye = np.asarray(eye, dtype=np.float64)
    if n == 0:
        return np.zeros((0, 3))

    from . import gpu_context
    gpu_context.ensure()
    out = np.empty((n, 3))
    for start in range(0, n, MAX_SAMPLES):
        stop = min(n, start + MAX_SAMPLES)
        out[start:stop] = _run(P[start:stop] - eye, N[start:stop], T[start:stop],
                               light_block, material_block)
    return out


def _run(P_rel, N, T, light_block, material_block):
    import gpu
    from gpu_extras.batch import batch_for_shader
    from .draw.shaders import eval_shader

    n = P_rel.shape[0]
    width = min(MAX_WIDTH, n)
    height = -(-n // width)
    textures = [_texture(a, width, height) for a in (P_rel, N, T)]
    light_ubo = gpu.types.GPUUniformBuf(light_block.tobytes())
    material_ubo = gpu.types.GPUUniformBuf(material_block.tobytes())
    shader = eval_shader()
    batch = batch_for_shader(shader, "TRIS", {"pos": [(-1, -1), (3, -1), (-1, 3)]})
    offscreen = gpu.types.GPUOffScreen(width, height, format="RGBA32F")
    try:
        with offscreen.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 0.0))
            with gpu.matrix.push_pop():
                gpu.state.blend_set("NONE")
                gpu.state.depth_test_set("NONE")
                shader.bind()
                shader.uniform_block("light", light_ubo)
                shader.uniform_block("material", material_ubo)
                for name, tex in zip(("position_tex", "normal_tex", "albedo_tex"), textures):
                    shader.uniform_sampler(name, tex)
                batch.draw(shader)
            pixels = fb.read_color(0, 0, width, height, 4, 0, "FLOAT")
    finally:
        offscreen.free()
    pixels.dimensions = width * height * 4
    rgba = np.asarray(pixels, dtype=np.float32).reshape(-1, 4)
    return rgba[:n, :3].astype(np.float64)
