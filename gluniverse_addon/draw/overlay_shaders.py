"""Shaders of the sky and the overlays (create_from_info, once per draw cache: draw.cache).

Vulkan/Metal-safe: no geometry stage, no #version, no uniforms in the GLSL; sizes are quads
built from triangles, never line_width_set / point_size_set.
"""
from __future__ import annotations

from .cache import gpu_cached
from .shader_source import source


def _sky_info():
    import gpu
    info = gpu.types.GPUShaderCreateInfo()
    info.typedef_source(source("star_types.glsl"))
    info.uniform_buf(0, "GluSky", "sky")
    info.fragment_out(0, "VEC4", "fragColor")
    return info


@gpu_cached
def star_shader():
    """Catalogue stars: one quad per star (dir, corner, flux = linear RGB x 10^(-0.4 V))."""
    import gpu
    info = _sky_info()
    info.vertex_in(0, "VEC3", "dir")
    info.vertex_in(1, "VEC2", "corner")
    info.vertex_in(2, "VEC3", "flux")
    iface = gpu.types.GPUStageInterfaceInfo("glu_star_iface")
    iface.smooth("VEC2", "v_offset")
    iface.flat("VEC3", "v_flux")
    info.vertex_out(iface)
    info.vertex_source(source("star_vert.glsl"))
    info.fragment_source(source("star_frag.glsl"))
    return gpu.shader.create_from_info(info)


@gpu_cached
def sky_background_shader():
    """The diffuse unresolved sky: a UV sphere of directions sampling an ecliptic map."""
    import gpu
    info = _sky_info()
    info.sampler(0, "FLOAT_2D", "diffuse_map")
    info.vertex_in(0, "VEC3", "dir")
    info.vertex_in(1, "VEC2", "uv")
    iface = gpu.types.GPUStageInterfaceInfo("glu_skybg_iface")
    iface.smooth("VEC2", "v_uv")
    info.vertex_out(iface)
    info.vertex_source(source("skybg_vert.glsl"))
    info.fragment_source(source("skybg_frag.glsl"))
    return gpu.shader.create_from_info(info)


def _coverage_shader(info, inputs, iface_name, vertex_file):
    """line_frag.glsl's antialiased coverage (v_color, v_shape; push constant target) after the vertex stage
    `vertex_file` with inputs [(type, name)]."""
    import gpu
    info.push_constant("VEC4", "target")
    for slot, (kind, name) in enumerate(inputs):
        info.vertex_in(slot, kind, name)
    iface = gpu.types.GPUStageInterfaceInfo(iface_name)
    iface.smooth("VEC4", "v_color")
    iface.smooth("VEC3", "v_shape")
    info.vertex_out(iface)
    info.fragment_out(0, "VEC4", "fragColor")
    info.vertex_source(source(vertex_file))
    info.fragment_source(source("line_frag.glsl"))
    return gpu.shader.create_from_info(info)


@gpu_cached
def line_shader():
    """Orbit lines: NDC positions, RGBA, and shape = (offset px, half width px)."""
    import gpu
    return _coverage_shader(gpu.types.GPUShaderCreateInfo(), [("VEC3", "pos"), ("VEC4", "color"), ("VEC3", "shape")],
                            "glu_line_iface", "line_vert.glsl")


@gpu_cached
def marker_shader():
    """Marker discs projected on the GPU: a slot index and a corner per vertex, the bodies in the GluMarkers
    block; line_shader's fragment stage (coverage over one pixel)."""
    import gpu
    info = gpu.types.GPUShaderCreateInfo()
    info.typedef_source(source("marker_types.glsl"))
    info.uniform_buf(0, "GluMarkers", "markers")
    return _coverage_shader(info, [("VEC2", "corner"), ("FLOAT", "slot")], "glu_marker_iface", "marker_vert.glsl")
