"""What GL-Universe owns in a .blend: its scenes, its collection, the objects and data in it.

Everything the builder makes carries the custom property gl_universe_owned; a rebuild removes
exactly that, so objects, materials and scenes the user added are never touched.
"""
import ast

import bpy

OWNED = "gl_universe_owned"


def collection_name(preset):
    return f"GL-Universe {preset}"


def reset_material(ob):
    """Put the object's lighting material back to the values it was built with."""
    saved = ob.get("gl_universe_default_material")
    if not saved:
        raise ValueError(f"object: {ob.name!r} was not built by GL-Universe")
    material = ast.literal_eval(saved)
    for key in ("emissive", "ambient", "diffuse", "specular", "shininess"):
        setattr(ob.gl_universe, key, material[key])


def find_scene(preset):
    for s in bpy.data.scenes:
        if s.get(OWNED) and s.get("gl_universe_preset") == preset:
            return s
    return None


def body_objects(scene):
    """{body name: object} for the bodies (and 'Stars') GL-Universe built in `scene`."""
    coll = bpy.data.collections.get(scene.get("gl_universe_collection", ""))
    if coll is None:
        return {}
    return {o.gl_universe.body: o for o in coll.objects if o.get(OWNED) and o.gl_universe.role != "NONE"}


# ----------------------------------------------------------------------------- cleanup

def _remove_owned(scene, coll_name):
    coll = bpy.data.collections.get(coll_name)
    if coll is None:
        return
    doomed = [o for o in coll.all_objects if o.get(OWNED)]
    datas = {o.data for o in doomed if o.data is not None}
    actions = {o.animation_data.action for o in doomed if o.animation_data and o.animation_data.action}
    mats = {s.material for o in doomed for s in o.material_slots if s.material is not None}
    for o in doomed:
        bpy.data.objects.remove(o)
    for a in actions:
        if a.get(OWNED) and a.users == 0:
            bpy.data.actions.remove(a)
    for d in datas:
        if d.get(OWNED) and d.users == 0:
            collection = {bpy.types.Mesh: bpy.data.meshes, bpy.types.Light: bpy.data.lights,
                          bpy.types.Camera: bpy.data.cameras}.get(type(d))
            if collection is not None:
                collection.remove(d)
    for m in mats:
        if m.get(OWNED) and m.users == 0:
            bpy.data.materials.remove(m)


def scene_and_collection(preset):
    scene = find_scene(preset)
    if scene is None:
        scene = bpy.data.scenes.new(collection_name(preset))
        scene[OWNED] = True
        scene["gl_universe_preset"] = preset
    name = scene.get("gl_universe_collection") or collection_name(preset)
    _remove_owned(scene, name)
    coll = bpy.data.collections.get(name)
    if coll is None or not coll.get(OWNED):
        coll = bpy.data.collections.new(name)
        coll[OWNED] = True
    if coll.name not in scene.collection.children:
        scene.collection.children.link(coll)
    scene["gl_universe_collection"] = coll.name
    return scene, coll


# ----------------------------------------------------------------------------- objects
