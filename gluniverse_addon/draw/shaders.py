"""Shaders, created once per draw cache (draw.cache) with gpu.shader.create_from_info.

Light and material parameters live in uniform buffers (GPUUniformBuf): push
constants over 128 bytes are not portable across Blender's GPU backends.
"""
from __future__ import annotations

from .cache import gpu_cached
from .shader_source import source


def _body_info(fragment_file, term=None, photometric=False):
    """A body shader: the lighting blocks, the eclipse shadow block, and optionally one term's block
    (rings.glsl's GluRings u_rings with the ring_table sampler, or limb.glsl's GluLimb u_limb) and
    photometry.glsl's GluPhotometry `photometry` (block 5)."""
    import gpu
    from .term_shaders import functions, types
    info = gpu.types.GPUShaderCreateInfo()
    typedefs = source("lighting_types.glsl") + source("transform_types.glsl") + source("shadows.glsl")
    info.typedef_source(typedefs + (types(term) if term else "") + (types("photometry.glsl") if photometric else ""))
    info.uniform_buf(0, "GluLight", "light")
    info.uniform_buf(1, "GluMaterial", "material")
    info.uniform_buf(2, "GluTransform", "xf")
    info.uniform_buf(3, "GluShadows", "shadows")
    info.sampler(0, "FLOAT_2D", "albedo")
    if term == "rings.glsl":
        info.uniform_buf(4, "GluRings", "u_rings")
        info.sampler(1, "FLOAT_2D", "ring_table")
    elif term == "limb.glsl":
        info.uniform_buf(4, "GluLimb", "u_limb")
    if photometric:
        info.uniform_buf(5, "GluPhotometry", "photometry")
    info.vertex_in(0, "VEC3", "pos")
    info.vertex_in(1, "VEC3", "nor")
    info.vertex_in(2, "VEC2", "uv")
    iface = gpu.types.GPUStageInterfaceInfo("glu_body_iface")
    iface.smooth("VEC3", "v_position")
    iface.smooth("VEC3", "v_normal")
    iface.smooth("VEC2", "v_uv")
    iface.smooth("VEC3", "v_object")
    info.vertex_out(iface)
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("lit_vert.glsl"))
    info.fragment_source((functions(term) if term else "") + (functions("photometry.glsl") if photometric else "") +
                         source(fragment_file))
    return gpu.shader.create_from_info(info)


@gpu_cached
def lit_shader():
    """Textured bodies with the lighting model or the physical photometry, eclipse shadows and the rings'
    shadow."""
    return _body_info("lit_frag.glsl", "rings.glsl", photometric=True)


@gpu_cached
def sun_shader():
    """The Sun's surface: a 5772 K blackbody darkened toward the limb per wavelength (Neckel & Labs 1994)."""
    return _body_info("sun_frag.glsl", "limb.glsl")


@gpu_cached
def unlit_shader():
    """The Sun's unlit core (the 2016 'simple colour' shader)."""
    return _body_info("unlit_frag.glsl")


@gpu_cached
def blit_shader():
    """Draws a linear RGBA texture over the bound framebuffer, sRGB encoded (the viewport composite)."""
    import gpu
    info = gpu.types.GPUShaderCreateInfo()
    info.sampler(0, "FLOAT_2D", "linear_frame")
    info.vertex_in(0, "VEC2", "pos")
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source("blit_vert.glsl"))
    info.fragment_source(source("blit_frag.glsl"))
    return gpu.shader.create_from_info(info)
