"""One sample per pixel: an evaluator shader over a full-screen triangle into an RGBA32F offscreen.

Sample i is texel (i % width, i // width) of each input texture and of the output.  The evaluator
shaders (eval_*.glsl here) include the add-on's GLSL by name (`#include "lighting.glsl"`), resolved
from gluniverse_addon/shaders.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from gluniverse_addon.draw import gpu_context, shader_source

HERE = Path(__file__).resolve().parent
MAX_WIDTH = 2048
_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$', re.MULTILINE)


def source(name):
    """Text of an evaluator shader here, its includes expanded from the add-on's shaders."""
    text = (HERE / name).read_text(encoding="utf-8")
    return _INCLUDE.sub(lambda m: shader_source.source(m.group(1)), text)


def evaluator(fragment_file, samplers, declare, fragment_prefix=""):
    """An evaluator shader: `declare(info)` adds its blocks, `samplers` are FLOAT_2D inputs from slot 0;
    fragment_prefix goes in front of the fragment source (a term's functions)."""
    import gpu
    gpu_context.ensure()
    info = gpu.types.GPUShaderCreateInfo()
    declare(info)
    for slot, name in enumerate(samplers):
        info.sampler(slot, "FLOAT_2D", name)
    info.vertex_in(0, "VEC2", "pos")
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("eval_vert.glsl"))
    info.fragment_source(fragment_prefix + source(fragment_file))
    return gpu.shader.create_from_info(info)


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
    gpu_context.ensure()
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
