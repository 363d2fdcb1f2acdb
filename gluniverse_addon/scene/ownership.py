"""What GL-Universe owns in a .blend, by identity.

A build records every data-block it made as a pointer in scene.gl_universe.owned, so a user's
duplicate of a body (which copies obj.gl_universe) is not ours, a renamed collection is still
found, and a rebuild removes exactly what the last build made.
"""
import bpy

from .state import BODY_ROLES


def collection_name(preset):
    return f"GL-Universe {preset}"


def find_scene(preset):
    """The scene built from `preset`, or None."""
    if not hasattr(bpy.types.Scene, "gl_universe"):
        return None
    for s in bpy.data.scenes:
        if s.gl_universe.preset == preset:
            return s
    return None


def owned_objects(scene, roles=None):
    """Objects the last build of `scene` made, optionally only those with a role in `roles`."""
    g = getattr(scene, "gl_universe", None)
    if g is None:
        return []
    obs = [i for i in g.owned_ids() if isinstance(i, bpy.types.Object)]
    return obs if roles is None else [o for o in obs if o.gl_universe.role in roles]


_bodies = {}


def body_objects(scene, *, check=True):
    """{body name: object} for the bodies (and 'Stars') GL-Universe built in `scene`.

    Remembered per build while every object in it still exists: the draw routine, the sky and the
    overlays ask on every redraw.  check=False skips the check that none was deleted, for a caller that
    reads every object at once and, on a ReferenceError, asks again with the check (draw_scene)."""
    g = getattr(scene, "gl_universe", None)
    key = (scene.session_uid, g.build_id) if g is not None else None
    cached = _bodies.get(key)
    if cached is not None:
        if not check:
            return dict(cached)
        try:
            for ob in cached.values():
                ob.session_uid                   # ReferenceError once deleted (a tenth of reading the role)
            return dict(cached)
        except ReferenceError:
            pass
    found = {o.gl_universe.body: o for o in owned_objects(scene, BODY_ROLES)}
    if key is not None and g.built:
        if len(_bodies) > 16:
            _bodies.clear()
        _bodies[key] = found
    return dict(found)


def shown_bodies(scene, view_layer, for_render):
    """body_objects() of the bodies a render (for_render) or the viewport shows in `view_layer` (is_shown)."""
    try:                                  # every body's visibility is read here: a deleted one raises
        objs = body_objects(scene, check=False)
        rendered = _rendered_collections(view_layer) if for_render else None
        return {n: o for n, o in objs.items() if _shown(o, view_layer, rendered)}
    except ReferenceError:
        return {n: o for n, o in body_objects(scene).items() if is_shown(o, view_layer, for_render)}


def is_shown(ob, view_layer, for_render):
    """Whether a render (for_render) or the viewport shows `ob` in `view_layer`, as Cycles and EEVEE
    decide: for a render, hide_render off and the object in a collection the layer renders (not
    excluded, no collection on the way hidden for render); in the viewport, ob.visible_get() (hide_viewport,
    the eye, the collections, local view)."""
    return _shown(ob, view_layer, _rendered_collections(view_layer) if for_render else None)


def _shown(ob, view_layer, rendered):
    if rendered is None:
        return ob.visible_get(view_layer=view_layer)
    return not ob.hide_render and any(c in rendered for c in ob.users_collection)


def _rendered_collections(view_layer):
    out, todo = set(), [view_layer.layer_collection]
    while todo:
        layer = todo.pop()
        if layer.exclude or layer.collection.hide_render:
            continue
        out.add(layer.collection)
        todo.extend(layer.children)
    return out


def anchor(scene, body, role="SYSTEM"):
    """The owned SYSTEM (orbit) or AXIS empty of `body`, or None."""
    for o in owned_objects(scene, (role,)):
        if o.gl_universe.body == body:
            return o
    return None


def is_owned(scene, ob):
    return any(o == ob for o in owned_objects(scene))


def reset_material(ob):
    """Put the object's lighting material back to the values it was built with."""
    if ob.gl_universe.role not in BODY_ROLES:
        raise ValueError(f"object: {ob.name!r} is not a GL-Universe body")
    ob.gl_universe.reset_material()


_COLLECTIONS = (("Object", "objects"), ("Mesh", "meshes"), ("Material", "materials"), ("Light", "lights"),
                ("Camera", "cameras"), ("Action", "actions"), ("Curve", "curves"), ("Image", "images"),
                ("Collection", "collections"))


def _data_collection(idblock):
    for type_name, attr in _COLLECTIONS:
        if isinstance(idblock, getattr(bpy.types, type_name)):
            return getattr(bpy.data, attr)
    return None


def remove_ids(ids):
    """Remove data-blocks a build made: objects first, then the data nothing else uses any more.

    A material or mesh the user has given to an object of their own keeps its users and stays.
    """
    ids = [i for i in ids if i is not None]
    for ob in [i for i in ids if isinstance(i, bpy.types.Object)]:
        bpy.data.objects.remove(ob)
    pending = [i for i in ids if not isinstance(i, bpy.types.Object)]
    while pending:                      # a material frees its image, a mesh its material: repeat
        kept = []
        for idblock in pending:
            try:
                users = idblock.users
            except ReferenceError:       # already freed with its owner
                continue
            collection = _data_collection(idblock)
            empty_collection = isinstance(idblock, bpy.types.Collection) and not idblock.objects \
                and not idblock.children
            if collection is not None and (users == 0 or empty_collection):
                collection.remove(idblock)
            else:
                kept.append(idblock)
        if len(kept) == len(pending):
            break
        pending = kept
