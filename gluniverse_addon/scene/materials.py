"""Node materials so Blender's own engines (EEVEE, Cycles, Workbench) show a sensible picture,
and texture lookup with a flat-colour fallback."""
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
        image.colorspace_settings.name = "sRGB"
        if image.size[0] == 0:
            raise RuntimeError("empty image")
        return image
    except RuntimeError as exc:
        warnings.warn(f"GL-Universe: texture {path} for {body} is unreadable ({exc}); using a flat colour")
        return None


def body_material(name, image, flat_color, *, emissive=False, strength=1.0):
    """Image texture (or flat colour) into Principled BSDF, or into Emission for the Sun and sky."""
    mat = bpy.data.materials.new(name)
    mat["gl_universe_owned"] = True
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    if emissive:
        shader = nodes.new("ShaderNodeEmission")
        shader.inputs["Strength"].default_value = strength
        colour_input = shader.inputs["Color"]
    else:
        shader = nodes.new("ShaderNodeBsdfPrincipled")
        shader.inputs["Roughness"].default_value = 0.8
        colour_input = shader.inputs["Base Color"]
    links.new(shader.outputs[0], out.inputs["Surface"])
    if image is not None:
        tex = nodes.new("ShaderNodeTexImage")
        tex.image = image
        links.new(tex.outputs["Color"], colour_input)
    else:
        colour_input.default_value = (*flat_color, 1.0)
    mat.diffuse_color = (*flat_color, 1.0)
    return mat
