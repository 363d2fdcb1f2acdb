"""Runs shaders/lighting.glsl on arbitrary samples and returns what the GPU computed.

shade() has the signature and meaning of glsl_reference.lighting.shade().  Each
sample is one pixel of an RGBA32F offscreen buffer; its inputs come from three
RGBA32F textures.  Positions are made camera-relative in float64 on the CPU
(P - eye, light - eye) before they are cast to float32, so solar-system
coordinates shade as accurately as coordinates near the origin.
"""
from __future__ import annotations

from functools import cache

import numpy as np

from gluniverse_addon.core import lighting as params
from gluniverse_addon.draw.shader_source import source

from .harness import evaluator, run_per_sample


def _lighting_blocks(info):
    info.typedef_source(source("lighting_types.glsl"))
    info.uniform_buf(0, "GluLight", "light")
    info.uniform_buf(1, "GluMaterial", "material")


@cache
def eval_shader():
    """Evaluates glu_shade() on per-sample inputs read from three RGBA32F textures."""
    return evaluator("eval_frag.glsl", ("position_tex", "normal_tex", "albedo_tex"), _lighting_blocks)


def shade(P, N, T, *, eye, light, material, global_ambient, model="blinn"):
    """GPU colour of each sample, (n, 3) float64 (float32 values), linear RGB, unclamped."""
    P, N, T = params.check_samples(P, N, T)
    n = P.shape[0]
    light_block = params.pack_light(light, global_ambient, model, eye)
    material_block = params.pack_material(material)
    eye = np.asarray(eye, dtype=np.float64)
    if n == 0:
        return np.zeros((0, 3))
    return run_per_sample(eval_shader(), {"position_tex": P - eye, "normal_tex": N, "albedo_tex": T},
                          blocks={"light": light_block, "material": material_block})[:, :3]
