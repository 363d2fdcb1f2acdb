"""The "Earth Atmosphere" object, so EEVEE and Cycles show the Earth's atmosphere from the same medium as the
GL path (core.atmosphere.EARTH; GL_UNIVERSE draws its own shell and skips this object, whose role is OTHER).

A sphere at the top of the shell around the Earth, a child of its axis empty, with an additive material: a
Transparent BSDF plus, seen by camera rays on front faces only, an emission of the in-scattered I/F of
core.atmosphere.plane_parallel (single scattering in a plane-parallel layer: limb brightening from the view
ray's zenith cosine at the ground, the day side's colour from the Rayleigh and Mie depths, nothing on the
night side) times the light colour, and in the physical photometry times 2^exposure (1 AU / r)^2 as the GL
shell is lit.  It casts no shadow and lights nothing.
"""
import math

import bpy

from ..core import atmosphere
from . import materials, mesh
from .drivers import add_driver, node_value
from .materials import _math, _node

NAME = "Earth Atmosphere"
NODE_SUN = "GLU atmosphere sun"          # Combine XYZ: the Sun's world position (driven)
NODE_LIGHT = "GLU atmosphere light"      # RGB: the light colour (driven)
NODE_SCALE = "GLU atmosphere scale"      # Value: 2^ev (1 AU / r)^2 (driven, physical photometry)
NODE_PHYSICAL = "GLU atmosphere physical"   # Value: 1 = the physical photometry (driven)


def _phase_sum(nodes, links, c, k, x0, y0):
    """pi (tau_R PR(c) + tau_Ms PM(c)) / tau per channel (3 sockets), core.atmosphere.plane_parallel's source."""
    g = k["mie_g"]
    one_c2 = _math(nodes, links, "MULTIPLY_ADD", c, c, location=(x0, y0))
    one_c2.node.inputs[2].default_value = 1.0
    denom = _math(nodes, links, "MULTIPLY_ADD", c, -2.0 * g, location=(x0, y0 - 150))
    denom.node.inputs[2].default_value = 1.0 + g * g
    pm = _math(nodes, links, "DIVIDE", _math(nodes, links, "MULTIPLY", one_c2, 3.0 / (8.0 * math.pi) * (1 - g * g)
                                             / (2 + g * g), location=(x0 + 200, y0)),
               _math(nodes, links, "POWER", denom, 1.5, location=(x0 + 200, y0 - 150)), location=(x0 + 400, y0 - 75))
    pr = _math(nodes, links, "MULTIPLY", one_c2, 3.0 / (16.0 * math.pi), location=(x0 + 400, y0 + 100))
    out = []
    for i, tau_r in enumerate(k["tau_rayleigh"]):
        tau = tau_r + k["tau_mie_extinction"]
        mie = _math(nodes, links, "MULTIPLY", pm, math.pi * k["tau_mie_scattering"] / tau,
                    location=(x0 + 600, y0 - 150 * i))
        out.append(_math(nodes, links, "MULTIPLY_ADD", pr, math.pi * tau_r / tau, location=(x0 + 800, y0 - 150 * i)))
        links.new(mie, out[-1].node.inputs[2])
    return out


def shell_material(name, params):
    """The additive node material (see the module's docstring); the drivers come from drive_shell()."""
    k = atmosphere.shell_constants(params)
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    mat.use_backface_culling = True
    if hasattr(mat, "surface_render_method"):
        mat.surface_render_method = "BLENDED"          # EEVEE: added over what lies behind
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    x0 = -2400
    geo = _node(nodes, "ShaderNodeNewGeometry", "GLU atmosphere geometry", (x0, 400))
    info = _node(nodes, "ShaderNodeObjectInfo", "GLU atmosphere object", (x0, 100))
    sun = _node(nodes, "ShaderNodeCombineXYZ", NODE_SUN, (x0, -100))
    n, v = geo.outputs["Normal"], geo.outputs["Incoming"]
    light = _math(nodes, links, "NORMALIZE", _math(nodes, links, "SUBTRACT", sun.outputs[0], info.outputs["Location"],
                                                    vector=True, location=(x0 + 200, 0)), vector=True,
                  location=(x0 + 400, 0))
    mu_top = _math(nodes, links, "DOT_PRODUCT", n, v, vector=True, location=(x0 + 600, 400))
    mu_sun = _math(nodes, links, "DOT_PRODUCT", n, light, vector=True, location=(x0 + 600, 200))
    c = _math(nodes, links, "MULTIPLY", _math(nodes, links, "DOT_PRODUCT", v, light, vector=True,
                                              location=(x0 + 600, 0)), -1.0, location=(x0 + 800, 0))
    # x = (top/R)^2 (1 - mu_top^2); mu = sqrt(1 - x) at the ground (>= 1e-4); limb = exp(-(sqrt(x) - 1)+ R/H_R)
    squared = _math(nodes, links, "MULTIPLY_ADD", mu_top, mu_top, location=(x0 + 800, 500))
    squared.node.inputs[2].default_value = -1.0                                  # mu_top^2 - 1
    x = _math(nodes, links, "MULTIPLY", squared, -k["top_squared"], location=(x0 + 1000, 500))
    mu = _math(nodes, links, "MAXIMUM", _math(nodes, links, "SQRT", _math(nodes, links, "MAXIMUM", _math(
        nodes, links, "SUBTRACT", 1.0, x, location=(x0 + 1200, 600)), 0.0, location=(x0 + 1400, 600)),
        location=(x0 + 1600, 600)), 1e-4, location=(x0 + 1800, 600))
    height = _math(nodes, links, "MAXIMUM", _math(nodes, links, "SUBTRACT", _math(nodes, links, "SQRT", x,
                                                                                  location=(x0 + 1200, 400)),
                                                  1.0, location=(x0 + 1400, 400)), 0.0, location=(x0 + 1600, 400))
    limb = _math(nodes, links, "EXPONENT", _math(nodes, links, "MULTIPLY", height, -k["radius_over_height"],
                                                 location=(x0 + 1800, 400)), location=(x0 + 2000, 400))
    mu0 = _math(nodes, links, "MAXIMUM", mu_sun, 0.0, location=(x0 + 800, 200))
    # mu0 / (mu + mu0) * limb, and 1/mu + 1/mu0
    share = _math(nodes, links, "MULTIPLY", _math(nodes, links, "DIVIDE", mu0, _math(
        nodes, links, "ADD", mu, mu0, location=(x0 + 2000, 250)), location=(x0 + 2200, 250)), limb,
        location=(x0 + 2400, 300))
    airmass = _math(nodes, links, "ADD", _math(nodes, links, "DIVIDE", 1.0, mu, location=(x0 + 2000, 700)),
                    _math(nodes, links, "DIVIDE", 1.0, _math(nodes, links, "MAXIMUM", mu0, 1e-4,
                                                             location=(x0 + 1800, 150)), location=(x0 + 2000, 150)),
                    location=(x0 + 2200, 700))
    sources = _phase_sum(nodes, links, c, k, x0 + 1000, -300)
    channels = []
    for i, (tau_r, source) in enumerate(zip(k["tau_rayleigh"], sources)):
        tau = tau_r + k["tau_mie_extinction"]
        slant = _math(nodes, links, "SUBTRACT", 1.0, _math(nodes, links, "EXPONENT", _math(
            nodes, links, "MULTIPLY", airmass, -tau, location=(x0 + 2400, 700 - 150 * i)),
            location=(x0 + 2600, 700 - 150 * i)), location=(x0 + 2800, 700 - 150 * i))
        channels.append(_math(nodes, links, "MULTIPLY", _math(nodes, links, "MULTIPLY", source, slant,
                                                              location=(x0 + 3000, 300 - 150 * i)),
                              share, location=(x0 + 3200, 300 - 150 * i)))
    rgb = _node(nodes, "ShaderNodeCombineXYZ", "GLU atmosphere I/F", (x0 + 3400, 200))
    for i, ch in enumerate(channels):
        links.new(ch, rgb.inputs[i])
    # the light: Lc, times 1 + physical (scale - 1)
    lc = _node(nodes, "ShaderNodeRGB", NODE_LIGHT, (x0 + 3400, -100))
    lc.outputs[0].default_value = (1.0, 1.0, 1.0, 1.0)
    scale = _node(nodes, "ShaderNodeValue", NODE_SCALE, (x0 + 3200, -300))
    scale.outputs[0].default_value = 1.0
    physical = _node(nodes, "ShaderNodeValue", NODE_PHYSICAL, (x0 + 3200, -450))
    lit = _math(nodes, links, "MULTIPLY_ADD", physical.outputs[0], _math(nodes, links, "SUBTRACT", scale.outputs[0],
                                                                         1.0, location=(x0 + 3400, -300)),
                location=(x0 + 3600, -350))
    lit.node.inputs[2].default_value = 1.0
    colour = _math(nodes, links, "SCALE", _math(nodes, links, "MULTIPLY", rgb.outputs[0], lc.outputs[0], vector=True,
                                                location=(x0 + 3800, 100)), None, vector=True, location=(x0 + 4000, 0))
    links.new(lit, colour.node.inputs["Scale"])
    # seen by camera rays, on front faces (the GL shell integrates the whole chord at its front face)
    path = _node(nodes, "ShaderNodeLightPath", "GLU atmosphere light path", (x0 + 3800, -300))
    strength = _math(nodes, links, "MULTIPLY", path.outputs["Is Camera Ray"], _math(
        nodes, links, "SUBTRACT", 1.0, geo.outputs["Backfacing"], location=(x0 + 3800, -500)),
        location=(x0 + 4000, -400))
    emission = _node(nodes, "ShaderNodeEmission", "GLU atmosphere emission", (x0 + 4200, 0))
    links.new(colour, emission.inputs["Color"])
    links.new(strength, emission.inputs["Strength"])
    transparent = _node(nodes, "ShaderNodeBsdfTransparent", "GLU atmosphere transparent", (x0 + 4200, 200))
    add = _node(nodes, "ShaderNodeAddShader", "GLU atmosphere add", (x0 + 4400, 100))
    links.new(transparent.outputs[0], add.inputs[0])
    links.new(emission.outputs[0], add.inputs[1])
    out = _node(nodes, "ShaderNodeOutputMaterial", "GLU atmosphere output", (x0 + 4600, 100))
    links.new(add.outputs[0], out.inputs["Surface"])
    mat.diffuse_color = (0.4, 0.6, 1.0, 0.1)
    cycles = getattr(mat, "cycles", None)
    if cycles is not None and hasattr(cycles, "emission_sampling"):
        cycles.emission_sampling = "NONE"
    return mat


def drive_shell(ob, scene, sun, earth, scale_mode):
    """The shell's drivers: the Sun's position, the light colour, the physical photometry's switch,
    2^exposure (1 AU / r)^2 with r the Sun-Earth distance through the scale's law, and hide_render following
    scene.gl_universe.show_atmosphere (the GL shell's switch)."""
    tree = ob.data.materials[0].node_tree
    for axis in range(3):
        add_driver(tree, node_value(NODE_SUN, axis, output=False), "s", {"s": ("LOC", sun, axis)})
        add_driver(tree, node_value(NODE_LIGHT), "c", {"c": ("SCENE", scene, f"gl_universe.light_color[{axis}]")},
                   index=axis)
    add_driver(tree, node_value(NODE_SCALE), materials.exposed_irradiance(scale_mode),
               {"ev": ("SCENE", scene, "gl_universe.exposure"), "d": ("LOC_DIFF", sun, earth)})
    add_driver(tree, node_value(NODE_PHYSICAL), "m", {"m": ("SCENE", scene, "gl_universe.photometry")})
    add_driver(ob, "hide_render", "1 - a", {"a": ("SCENE", scene, "gl_universe.show_atmosphere")})


def add_earth_atmosphere(b, earth_axis, earth, sun, radius_scale, segments, rings):
    """The "Earth Atmosphere" object around `earth` (a child of its axis empty `earth_axis`); radius_scale:
    scene units per km of the Earth's radius (the factor its mesh was made with); segments, rings: the mesh's."""
    if not (isinstance(radius_scale, (int, float)) and math.isfinite(radius_scale) and radius_scale > 0):
        raise ValueError(f"radius_scale: must be a finite number > 0, got {radius_scale!r}")
    g = earth.gl_universe
    depth_km = atmosphere.EARTH["top"] - atmosphere.EARTH["radius"]
    params = dict(atmosphere.EARTH, radius=float(g.true_radii_km[0]), top=float(g.true_radii_km[0]) + depth_km)
    r_eq, r_pol = g.radii[0] + depth_km * radius_scale, g.radii[2] + depth_km * radius_scale
    me = b.own(mesh.uv_sphere_mesh(NAME, segments, rings, r_eq, r_pol))
    me.materials.append(b.own(shell_material(f"GL-Universe {NAME}", params)))
    ob = b.obj(NAME, me, parent=earth_axis, role="OTHER", body="Earth")
    ob.visible_shadow = False
    ob.visible_diffuse = ob.visible_glossy = ob.visible_transmission = ob.visible_volume_scatter = False
    drive_shell(ob, b.scene, sun, earth, b.o.get("scale"))
    return ob
