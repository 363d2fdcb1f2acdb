"""Shaders of the eclipse-shadow contract (shaders/shadows.glsl), created once per draw cache (draw.cache)."""
from __future__ import annotations

from .cache import gpu_cached
from .shader_source import source


def declare_shadow_block(info, slot):
    """Declare the GluShadows struct and bind the block `shadows` at `slot` of a create-info.

    The struct comes from shadows.glsl itself (its include guard keeps a later
    `#include "shadows.glsl"` in the fragment source from declaring it twice)."""
    text = source("shadows.glsl")
    info.typedef_source(text[: text.index("#ifndef GLU_SHADOWS_FUNCTIONS")])
    info.uniform_buf(slot, "GluShadows", "shadows")


@gpu_cached
def shadow_eval_shader():
    """Evaluates the shadow functions on per-sample inputs from three RGBA32F textures."""
    import gpu
    info = gpu.types.GPUShaderCreateInfo()
    declare_shadow_block(info, 0)
    info.push_constant("INT", "mode")
    info.sampler(0, "FLOAT_2D", "a_tex")
    info.sampler(1, "FLOAT_2D", "b_tex")
    info.sampler(2, "FLOAT_2D", "c_tex")
    info.vertex_in(0, "VEC2", "pos")
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("eval_vert.glsl"))
    info.fragment_source(source("shadow_eval_frag.glsl"))
    return gpu.shader.create_from_info(info)
