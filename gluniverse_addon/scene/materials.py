"""Node materials that give EEVEE and Cycles the report's lighting, and texture lookup with a
flat-colour fallback.

A lit body is a Principled BSDF: base colour Md*T (times a light factor, 1 unless the lamps need a
per-body correction), emission T*(Me + Ga*Ma + att*La*Ma) for the emissive and ambient terms, and a
GGX highlight matched to Blinn-Phong (see docs/engines.md). The Sun and the sky are emission
T*(Me + Ga*Ma) seen by camera rays only, so in Cycles they light nothing (the lamps do that).
"""
import math
import warnings
from pathlib import Path

import bpy

_HERE = Path(__file__).resolve().parent.parent
TEXTURE_DIRS = (_HERE / "textures", _HERE.parent / "textures")   # installed zip, then checkout


SHIPPED_SIZE = 2048


def texture_path(file_name, size=SHIPPED_SIZE):
    """The map file: textures/<size>/<file> for a non-shipped size, else textures/<file>."""
    for folder in TEXTURE_DIRS:
        path = folder / file_name if size == SHIPPED_SIZE else folder / str(size) / file_name
        if path.is_file():
            return path
    if size != SHIPPED_SIZE:
        shipped = texture_path(file_name)
        if shipped is not None:
            warnings.warn(f"GL-Universe: no {size}-wide {file_name} (make it with scripts/make_textures.py "
                          f"--size {size} --out textures/{size}); using the {SHIPPED_SIZE}-wide one")
        return shipped
    return None


def load_image(file_name, body, size=SHIPPED_SIZE):
    """The body's texture image, or None (with a warning) if the file is missing or unreadable."""
    path = texture_path(file_name, size)
    if path is None:
        warnings.warn(f"GL-Universe: texture {file_name!r} for {body} not found; using a flat colour")
        return None
    try:
        image = bpy.data.images.load(str(path), check_existing=True)
        if image.colorspace_settings.name != "sRGB":     # setting it again re-uploads the texture
            image.colorspace_settings.name = "sRGB"
        if image.size[0] == 0:
            raise RuntimeError("empty image")
        return image
    except RuntimeError as exc:
        warnings.warn(f"GL-Universe: texture {path} for {body} is unreadable ({exc}); using a flat colour")
        return None


NODE_T = "GLU texture"            # Image Texture or RGB node: T
NODE_MD = "GLU diffuse"           # RGB: Md
NODE_EMIT = "GLU emission"        # RGB: Me + Ga*Ma
NODE_LA = "GLU light ambient"     # RGB: La*Ma, scaled by the attenuation
NODE_ATT = "GLU attenuation"      # Value: att(d) (driven by lights.py for lit bodies)
NODE_FACTOR = "GLU light factor"  # Value: per-body irradiance correction (1 with sun lamps)
NODE_BSDF = "GLU bsdf"
PRINCIPLED_F0 = 0.04              # Fresnel reflectance at normal incidence for IOR 1.5


def _node(nodes, kind, name, location):
    node = nodes.new(kind)
    node.name = node.label = name
    node.location = location
    return node


def body_material(name, image, flat_color, *, emissive=False):
    """A node material for a body (Principled) or for the Sun and sky (`emissive`: camera-only emission).

    Colours and strengths are placeholders until sync_material() copies the lighting values in.
    """
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = _node(nodes, "ShaderNodeOutputMaterial", "GLU output", (900, 0))
    if image is not None:
        tex = _node(nodes, "ShaderNodeTexImage", NODE_T, (-600, 0))
        tex.image = image
    else:
        tex = _node(nodes, "ShaderNodeRGB", NODE_T, (-600, 0))
        tex.outputs[0].default_value = (*flat_color, 1.0)
    emit_rgb = _node(nodes, "ShaderNodeRGB", NODE_EMIT, (-900, -300))
    la_rgb = _node(nodes, "ShaderNodeRGB", NODE_LA, (-900, -500))
    att = _node(nodes, "ShaderNodeValue", NODE_ATT, (-900, -700))
    att.outputs[0].default_value = 1.0
    emit_sum = _node(nodes, "ShaderNodeVectorMath", "GLU emission + att*La*Ma", (-600, -400))
    emit_sum.operation = "MULTIPLY_ADD"
    links.new(la_rgb.outputs[0], emit_sum.inputs[0])
    links.new(att.outputs[0], emit_sum.inputs[1])
    links.new(emit_rgb.outputs[0], emit_sum.inputs[2])
    emit_mul = _node(nodes, "ShaderNodeVectorMath", "GLU T*emission", (-300, -300))
    emit_mul.operation = "MULTIPLY"
    links.new(tex.outputs["Color"], emit_mul.inputs[0])
    links.new(emit_sum.outputs[0], emit_mul.inputs[1])
    if emissive:
        shader = _node(nodes, "ShaderNodeEmission", NODE_BSDF, (300, 0))
        path = _node(nodes, "ShaderNodeLightPath", "GLU light path", (0, 200))
        links.new(emit_mul.outputs[0], shader.inputs["Color"])
        links.new(path.outputs["Is Camera Ray"], shader.inputs["Strength"])
    else:
        shader = _node(nodes, "ShaderNodeBsdfPrincipled", NODE_BSDF, (300, 0))
        md = _node(nodes, "ShaderNodeRGB", NODE_MD, (-600, 300))
        factor = _node(nodes, "ShaderNodeValue", NODE_FACTOR, (-600, 500))
        factor.outputs[0].default_value = 1.0
        base = _node(nodes, "ShaderNodeVectorMath", "GLU Md*T", (-300, 200))
        base.operation = "MULTIPLY"
        scaled = _node(nodes, "ShaderNodeVectorMath", "GLU Md*T*factor", (-100, 200))
        scaled.operation = "SCALE"
        level = _node(nodes, "ShaderNodeMath", "GLU specular level", (-100, 450))
        level.operation = "MULTIPLY"
        links.new(tex.outputs["Color"], base.inputs[0])
        links.new(md.outputs[0], base.inputs[1])
        links.new(base.outputs[0], scaled.inputs[0])
        links.new(factor.outputs[0], scaled.inputs["Scale"])
        links.new(factor.outputs[0], level.inputs[1])
        links.new(scaled.outputs[0], shader.inputs["Base Color"])
        links.new(level.outputs[0], shader.inputs["Specular IOR Level"])
        links.new(emit_mul.outputs[0], shader.inputs["Emission Color"])
        shader.inputs["Emission Strength"].default_value = 1.0
        shader.inputs["Metallic"].default_value = 0.0
        shader.inputs["IOR"].default_value = 1.5
    links.new(shader.outputs[0], out.inputs["Surface"])
    mat.diffuse_color = (*flat_color, 1.0)
    return mat


def highlight(specular, shininess):
    """Principled (roughness, specular IOR level, tint) for a Blinn-Phong highlight Ms (N.H)^n.

    GGX with alpha^2 = 2/(n+2) has the same peak curvature as (N.H)^n; the level makes the peak
    radiance at normal incidence equal Ms*Lc*att when the base colour matches Md*T under a lamp of
    irradiance pi*Lc*att: F0 = 8 Ms/(n+2), level = F0 / (2 * 0.04).
    """
    if not (math.isfinite(shininess) and shininess >= 0.0):
        raise ValueError(f"shininess: must be a finite number >= 0, got {shininess!r}")
    peak = max(float(c) for c in specular)
    if peak < 0.0 or not math.isfinite(peak):
        raise ValueError(f"specular: colours must be finite and >= 0, got {tuple(specular)!r}")
    roughness = min(1.0, max(0.02, (2.0 / (shininess + 2.0)) ** 0.25))
    f0 = min(1.0, 8.0 * peak / (shininess + 2.0))
    tint = tuple(float(c) / peak for c in specular) if peak > 0 else (1.0, 1.0, 1.0)
    return roughness, f0 / (2.0 * PRINCIPLED_F0), tint


def emission_colour(material, global_ambient):
    """Me + Ga*Ma per channel: the report's terms that depend neither on N.L nor on the distance."""
    return tuple(float(e) + float(ga) * float(a)
                 for e, ga, a in zip(material["emissive"], global_ambient, material["ambient"]))


def sync_material(ob, lighting, *, unlit_colour=None):
    """Copy ob.gl_universe's material and the scene lighting into ob's node material.

    lighting: {"global_ambient", "light_ambient"} (3-tuples); the light ambient term is La*Ma
    times the "GLU attenuation" value, which lights.py drives. unlit_colour: for the 2016
    geocentric Sun (unlit core only), the flat colour shown instead of T*(Me + Ga*Ma).
    """
    g = ob.gl_universe
    mat = ob.data.materials[0] if ob.data.materials else None
    if mat is None or NODE_BSDF not in mat.node_tree.nodes:
        raise ValueError(f"object: {ob.name!r} has no GL-Universe node material")
    nodes = mat.node_tree.nodes
    material = {k: tuple(getattr(g, k)) for k in ("emissive", "ambient", "diffuse", "specular")}
    emit = emission_colour(material, lighting["global_ambient"])
    la = tuple(float(x) * float(a) for x, a in zip(lighting["light_ambient"], material["ambient"]))
    if unlit_colour is not None:
        tex = nodes[NODE_T]
        if tex.bl_idname != "ShaderNodeRGB":
            nodes.remove(tex)
            tex = _node(nodes, "ShaderNodeRGB", NODE_T, (-600, 0))
            mat.node_tree.links.new(tex.outputs[0], nodes["GLU T*emission"].inputs[0])
        tex.outputs[0].default_value = (1.0, 1.0, 1.0, 1.0)
        emit, la = tuple(unlit_colour), (0.0, 0.0, 0.0)
    nodes[NODE_EMIT].outputs[0].default_value = (*emit, 1.0)
    nodes[NODE_LA].outputs[0].default_value = (*la, 1.0)
    bsdf = nodes[NODE_BSDF]
    if bsdf.bl_idname == "ShaderNodeBsdfPrincipled":
        nodes[NODE_MD].outputs[0].default_value = (*material["diffuse"], 1.0)
        roughness, level, tint = highlight(material["specular"], g.shininess)
        bsdf.inputs["Roughness"].default_value = roughness
        nodes["GLU specular level"].inputs[0].default_value = level
        bsdf.inputs["Specular Tint"].default_value = (*tint, 1.0)
    return mat
