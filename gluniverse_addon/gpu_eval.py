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


def sample_texture(rows, width, height):
    """Per-sample inputs (n, k <= 4) as a width x height RGBA32F texture, sample i at texel (i % width, i // width)."""
    import gpu
    rows = np.asarray(rows, dtype=np.float64)
    data = np.zeros((width * height, 4), dtype=np.float32)
    data[: rows.shape[0], : rows.shape[1]] = rows
    buf = gpu.types.Buffer("FLOAT", data.size, data.ravel())
    return gpu.types.GPUTexture((width, height), format="RGBA32F", data=buf)


def run_per_sample(shader, inputs, *, blocks, samplers=None, ints=None, max_width=MAX_WIDTH):
    """Run an evaluator `shader` once per sample: (n, 4) float64 of the float32 RGBA it writes.

    inputs: {sampler name: (n, k <= 4) array}, one texel per sample; blocks: {uniform block name:
    bytes or array}; samplers: other textures by name; ints: int uniforms.  A full-screen triangle
    over an RGBA32F offscreen of ceil(n / width) rows; chunks of max_width x 2048 samples.
    """
    import gpu
    from gpu_extras.batch import batch_for_shader
    arrays = {k: np.asarray(v, dtype=np.float64) for k, v in inputs.items()}
    n = next(iter(arrays.values())).shape[0]
    out = np.empty((n, 4))
    ubos = {k: gpu.types.GPUUniformBuf(v if isinstance(v, bytes) else np.ascontiguousarray(v, np.float32).tobytes())
            for k, v in blocks.items()}
    batch = batch_for_shader(shader, "TRIS", {"pos": [(-1, -1), (3, -1), (-1, 3)]})
    chunk = max_width * 2048
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        m = stop - start
        width = min(max_width, m)
        height = -(-m // width)
        textures = {k: sample_texture(a[start:stop], width, height) for k, a in arrays.items()}
        offscreen = gpu.types.GPUOffScreen(width, height, format="RGBA32F")
        try:
            with offscreen.bind():
                fb = gpu.state.active_framebuffer_get()
                fb.clear(color=(0.0, 0.0, 0.0, 0.0))
                with gpu.matrix.push_pop():
                    gpu.state.blend_set("NONE")
                    gpu.state.depth_test_set("NONE")
                    shader.bind()
                    for name, ubo in ubos.items():
                        shader.uniform_block(name, ubo)
                    for name, value in (ints or {}).items():
                        shader.uniform_int(name, value)
                    for name, tex in {**textures, **(samplers or {})}.items():
                        shader.uniform_sampler(name, tex)
                    batch.draw(shader)
                pixels = fb.read_color(0, 0, width, height, 4, 0, "FLOAT")
        finally:
            offscreen.free()
        pixels.dimensions = width * height * 4
        out[start:stop] = np.asarray(pixels, dtype=np.float32).reshape(-1, 4)[:m]
    return out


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
    from .draw.shaders import eval_shader
    gpu_context.ensure()
    return run_per_sample(eval_shader(), {"position_tex": P - eye, "normal_tex": N, "albedo_tex": T},
                          blocks={"light": light_block, "material": material_block})[:, :3]
