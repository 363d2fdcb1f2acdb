"""Shaders, created once per process with gpu.shader.create_from_info.

Light and material parameters live in uniform buffers (GPUUniformBuf): push
constants over 128 bytes are not portable across Blender's GPU backends.
"""
from __future__ import annotations

from functools import cache

from .shader_source import source


def _lighting_blocks(info):
    info.typedef_source(source("lighting_types.glsl"))
    info.uniform_buf(0, "GluLight", "light")
    info.uniform_buf(1, "GluMaterial", "material")


@cache
def eval_shader():
    """Evaluates glu_shade() on per-sample inputs read from three RGBA32F textures."""
    import gpu
    info = gpu.types.GPUShaderCreateInfo()
    _lighting_blocks(info)
    info.sampler(0, "FLOAT_2D", "position_tex")
    info.sampler(1, "FLOAT_2D", "normal_tex")
    info.sampler(2, "FLOAT_2D", "albedo_tex")
    info.vertex_in(0, "VEC2", "pos")
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("eval_vert.glsl"))
    info.fragment_source(source("eval_frag.glsl"))
    return gpu.shader.create_from_info(info)
