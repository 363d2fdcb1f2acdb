"""The "Saturn Rings" object, so EEVEE and Cycles show the rings from the same profile as the GL path.

An annulus in the local x-y plane of Saturn's axis empty (whose z is Saturn's IAU pole), from the
C ring's inner to the A ring's outer edge (core.rings), radial UVs (u = 0 inner .. 1 outer), and
a node material: the 1-D profile as an image (rgb albedo, alpha 1 - exp(-tau)), opacity
1 - exp(-tau/|cos|) from the view angle, diffuse on the lit side, translucent (exp(-tau) of it)
so the unlit side glows with transmitted light.
"""
import math

import bpy
import numpy as np

from ..core import rings

NAME = "Saturn Rings"


def _own(b, idblock):
    own = getattr(b, "own", None)
    return own(idblock) if own else idblock


def annulus_mesh(name, r_in, r_out, segments):
    """Annulus mesh in z = 0: `segments` quads around, seam duplicated, UV u radial, v around."""
    if not (isinstance(segments, int) and 16 <= segments <= 4096):
        raise ValueError(f"segments: must be an integer in [16, 4096], got {segments!r}")
    if not (0 < r_in < r_out and math.isfinite(r_out)):
        raise ValueError(f"radii: need 0 < r_in < r_out, got {r_in}, {r_out}")
    angles = np.linspace(0.0, 2 * math.pi, segments + 1)
    ring_xy = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    verts = np.concatenate([np.c_[ring_xy * r_in, np.zeros(segments + 1)],
                            np.c_[ring_xy * r_out, np.zeros(segments + 1)]])
    k = np.arange(segments)
    inner, outer = k, k + segments + 1
    faces = np.stack([inner, outer, outer + 1, inner + 1], axis=1)     # counter-clockwise seen from +z
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts.tolist(), [], faces.tolist())
    uv = me.uv_layers.new(name="UVMap")
    loop_verts = np.empty(len(me.loops), dtype=np.int64)
    me.loops.foreach_get("vertex_index", loop_verts)
    u = (loop_verts >= segments + 1).astype(np.float64)
    v = angles[loop_verts % (segments + 1)] / (2 * math.pi)
    uv.data.foreach_set("uv", np.stack([u, v], axis=1).ravel())
    me.update()
    return me


def profile_image(name, texels=rings.TABLE_TEXELS):
    """The radial profile as a float image texels x 1: rgb albedo, alpha 1 - exp(-tau) (packed)."""
    table = rings.profile(texels)
    pixels = np.empty((texels, 4))
    pixels[:, :3] = table[:, :3]
    pixels[:, 3] = -np.expm1(-table[:, 3])
    image = bpy.data.images.new(name, texels, 1, alpha=True, float_buffer=True)
    image.alpha_mode = "CHANNEL_PACKED"          # alpha is data (opacity), not premultiplied coverage
    image.pixels.foreach_set(pixels.astype(np.float32).ravel())
    image.pack()
    return image


def ring_material(name, image):
    """Transparent from the view angle; diffuse plus translucent albedo from the profile."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    mat.use_backface_culling = False
    if hasattr(mat, "surface_render_method"):
        mat.surface_render_method = "DITHERED"
    nt = mat.node_tree
    nodes, links = nt.nodes, nt.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    tex = nodes.new("ShaderNodeTexImage")
    tex.image, tex.interpolation, tex.extension = image, "Linear", "EXTEND"
    uv = nodes.new("ShaderNodeUVMap")
    uv.uv_map = "UVMap"
    links.new(uv.outputs["UV"], tex.inputs["Vector"])
    geo = nodes.new("ShaderNodeNewGeometry")

    def math_node(op, a=None, b=None):
        n = nodes.new("ShaderNodeMath")
        n.operation = op
        for slot, value in ((0, a), (1, b)):
            if isinstance(value, (int, float)):
                n.inputs[slot].default_value = value
            elif value is not None:
                links.new(value, n.inputs[slot])
        return n.outputs[0]

    dot = nodes.new("ShaderNodeVectorMath")
    dot.operation = "DOT_PRODUCT"
    links.new(geo.outputs["Normal"], dot.inputs[0])
    links.new(geo.outputs["Incoming"], dot.inputs[1])
    mu = math_node("MAXIMUM", math_node("ABSOLUTE", dot.outputs["Value"]), 1e-3)
    normal_t = math_node("SUBTRACT", 1.0, tex.outputs["Alpha"])            # exp(-tau)
    slant_t = math_node("POWER", normal_t, math_node("DIVIDE", 1.0, mu))   # exp(-tau/mu)
    alpha = math_node("SUBTRACT", 1.0, slant_t)
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    translucent = nodes.new("ShaderNodeBsdfTranslucent")
    links.new(tex.outputs["Color"], diffuse.inputs["Color"])
    links.new(tex.outputs["Color"], translucent.inputs["Color"])
    sides = nodes.new("ShaderNodeMixShader")
    links.new(normal_t, sides.inputs["Fac"])                # thin ring: more light comes through
    links.new(diffuse.outputs[0], sides.inputs[1])
    links.new(translucent.outputs[0], sides.inputs[2])
    transparent = nodes.new("ShaderNodeBsdfTransparent")
    cover = nodes.new("ShaderNodeMixShader")
    links.new(alpha, cover.inputs["Fac"])
    links.new(transparent.outputs[0], cover.inputs[1])
    links.new(sides.outputs[0], cover.inputs[2])
    links.new(cover.outputs[0], out.inputs["Surface"])
    mat.diffuse_color = (0.6, 0.52, 0.42, 0.8)
    return mat


def add_saturn_rings(b, saturn_axis, radius_scale, *, segments=256):
    """The "Saturn Rings" object, a child of Saturn's axis empty; radius_scale: scene units per km
    of Saturn's radius (the same factor the body's mesh was made with)."""
    if not (isinstance(radius_scale, (int, float)) and math.isfinite(radius_scale) and radius_scale > 0):
        raise ValueError(f"radius_scale: must be a finite number > 0, got {radius_scale!r}")
    if saturn_axis is None:
        raise ValueError("saturn_axis: Saturn's axis empty is required")
    _, _, r_in, r_out = rings.radii_km()
    me = _own(b, annulus_mesh(NAME, r_in * radius_scale, r_out * radius_scale, segments))
    image = _own(b, profile_image(f"GL-Universe {NAME} profile"))
    me.materials.append(_own(b, ring_material(f"GL-Universe {NAME}", image)))
    ob = b.obj(NAME, me, parent=saturn_axis)
    g = getattr(ob, "gl_universe", None)
    if g is not None and hasattr(g, "role"):
        g.role, g.body = "OTHER", "Saturn"
    return ob
