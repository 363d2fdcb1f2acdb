"""Shaders for the lighting terms in shaders/rings.glsl, atmosphere.glsl and limb.glsl.

Each term file holds its std140 struct, a `/* glu: functions */` line, then its functions.
types() and functions() split it, so a caller puts the struct in typedef_source and the functions
in front of its own stage source.  eval_shader(term) builds the evaluator gpu_eval_terms runs.
"""
from __future__ import annotations

from functools import cache

from .shader_source import source

MARKER = "/* glu: functions */"
# term: (file, struct, uniform-block instance name, table sampler or None, define)
TERMS = {
    "rings_shade": ("rings.glsl", "GluRings", "u_rings", "ring_table", "GLU_TERM_RINGS_SHADE"),
    "ring_shadow": ("rings.glsl", "GluRings", "u_rings", "ring_table", "GLU_TERM_RING_SHADOW"),
    "planet_shadow": ("rings.glsl", "GluRings", "u_rings", "ring_table", "GLU_TERM_PLANET_SHADOW"),
    "atmosphere": ("atmosphere.glsl", "GluAtmosphere", "u_atmosphere", "atm_lut", "GLU_TERM_ATMOSPHERE"),
    "atmosphere_transmittance": ("atmosphere.glsl", "GluAtmosphere", "u_atmosphere", None,
                                 "GLU_TERM_ATMOSPHERE_TRANSMITTANCE"),
    "limb": ("limb.glsl", "GluLimb", "u_limb", None, "GLU_TERM_LIMB"),
    "glare": ("limb.glsl", "GluLimb", "u_limb", None, "GLU_TERM_GLARE"),
}


def _split(file_name):
    text = source(file_name)
    if text.count(MARKER) != 1:
        raise ValueError(f"{file_name}: expected exactly one {MARKER!r} line")
    return text.split(MARKER)


def types(file_name):
    """The struct part of a term file (for GPUShaderCreateInfo.typedef_source)."""
    return _split(file_name)[0]


def functions(file_name):
    """The function part of a term file (to prepend to a stage source)."""
    return _split(file_name)[1]


@cache
def eval_shader(term):
    """Evaluates one term on per-sample inputs from three RGBA32F textures (in0..in2)."""
    import gpu
    if term not in TERMS:
        raise ValueError(f"term: must be one of {sorted(TERMS)}, got {term!r}")
    file_name, struct, block, table, define = TERMS[term]
    info = gpu.types.GPUShaderCreateInfo()
    info.define(define)
    info.typedef_source(types(file_name))
    info.uniform_buf(0, struct, block)
    for slot, name in enumerate(("in0", "in1", "in2")):
        info.sampler(slot, "FLOAT_2D", name)
    if table:
        info.sampler(3, "FLOAT_2D", table)
    info.vertex_in(0, "VEC2", "pos")
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("eval_vert.glsl"))
    info.fragment_source(functions(file_name) + source("eval_terms_frag.glsl"))
    return gpu.shader.create_from_info(info)
