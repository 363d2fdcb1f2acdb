"""build_scene(), frame_to_jd() and jd_to_frame(): the presets as Blender data, on one epoch.

No bpy.ops and no UI context: the same call works from an operator, a script,
`blender --background` and pytest.  A build goes into a staging collection; only when every piece
exists does it replace what the previous build of the preset made, so a failed build leaves the
old scene as it was, and what the user added (objects, children of bodies) is kept.
"""
from __future__ import annotations

import re
import uuid

import bpy

from . import classic_scene, lights, solar_scene, state
from .builder import Builder
from ..core.options import PRESETS, validate  # noqa: F401  (PRESETS is part of the package's API)
from .ownership import collection_name, find_scene, remove_ids

_SUFFIX = re.compile(r"\.\d{3}$")


def _state(scene):
    g = getattr(scene, "gl_universe", None)
    if g is None or not g.built:
        raise ValueError(f"scene: {scene.name!r} was not built by GL-Universe")
    return g


def frame_to_jd(scene, frame) -> float:
    """TDB Julian date shown at `frame` (float64; frames may be fractional).

    Depends only on what the build stored (the date at the epoch frame and the days per frame):
    editing the timeline afterwards changes nothing.
    """
    g = _state(scene)
    return g.epoch_jd + (float(frame) - g.epoch_frame) * g.days_per_frame


def jd_to_frame(scene, jd_tdb) -> float:
    """The (fractional) frame that shows the TDB Julian date `jd_tdb`; inverse of frame_to_jd."""
    g = _state(scene)
    return g.epoch_frame + (float(jd_tdb) - g.epoch_jd) / g.days_per_frame


def build_scene(preset, **options) -> "bpy.types.Scene":
    """Build (or rebuild) a preset as a Blender scene and return it.

    preset: "geocentric", "heliocentric" (the 2016 scenes) or "solar_system".
    options: date (UTC ISO 8601, the date at epoch_frame), epoch_frame (default frame_start),
    days_per_frame, frame_start, frame_end, fps, scale ("classic" | "compressed" | "true"), focus,
    segments, rings, tolerance_px, textures, texture_size, orbit_curves (curve objects of the orbits
    for EEVEE and Cycles; solar_system).
    Bad options raise ValueError naming the option before anything changes.
    """
    opts = validate(preset, options)
    state.ensure_registered()
    scene = find_scene(preset)
    new_scene = scene is None
    if new_scene:
        scene = bpy.data.scenes.new(collection_name(preset))
    staging = bpy.data.collections.new(collection_name(preset))
    b = Builder(scene, staging, opts)
    try:
        if preset == "solar_system":
            solar_scene.build(b)
        else:
            classic_scene.build(b, preset)
        built = {o.gl_universe.body: o for o in b.made if isinstance(o, bpy.types.Object)
                 and o.gl_universe.role in ("BODY", "SUN")}
        if "Sun" in built:
            lights.add_sun_lights(b, built["Sun"], {n: o for n, o in built.items() if n != "Sun"})
    except BaseException:
        remove_ids(b.made)
        bpy.data.collections.remove(staging)
        if new_scene:
            bpy.data.scenes.remove(scene)
        raise
    _swap(scene, staging, b, new_scene)
    scene.frame_set(scene.frame_start)
    return scene


def _swap(scene, staging, b, new_scene):
    """Replace the previous build's data-blocks by this build's; keep what the user added."""
    o, g = b.o, scene.gl_universe
    old = g.owned_ids()
    old_objects = [i for i in old if isinstance(i, bpy.types.Object)]
    by_key = {(ob.gl_universe.role, ob.gl_universe.body): ob for ob in b.made if isinstance(ob, bpy.types.Object)}
    adopted = []        # user objects parented to something we are about to remove
    for child in bpy.data.objects:
        if child.parent is not None and child.parent in old_objects and child not in old_objects:
            key = (child.parent.gl_universe.role, child.parent.gl_universe.body)
            adopted.append((child, by_key.get(key), child.matrix_world.copy(), child.matrix_parent_inverse.copy()))
    old_camera = scene.camera
    coll = g.collection
    g.owned.clear()
    remove_ids([i for i in old if i != coll])
    if coll is None or coll.name not in bpy.data.collections:
        coll = staging
    else:
        for ob in list(staging.objects):
            coll.objects.link(ob)
            staging.objects.unlink(ob)
        bpy.data.collections.remove(staging)
    if coll.name not in scene.collection.children:
        scene.collection.children.link(coll)
    for idblock in b.made:               # made while the old set existed: "Earth.001" -> "Earth"
        base = _SUFFIX.sub("", idblock.name)
        if base != idblock.name:
            idblock.name = base
    for child, parent, world, inverse in adopted:
        if parent is not None:
            child.parent = parent
            child.matrix_parent_inverse = inverse
        else:
            child.matrix_world = world
    if new_scene or old_camera is None or old_camera in old_objects:
        scene.camera = b.camera
    if new_scene:
        scene.render.resolution_x, scene.render.resolution_y = 1280, 720
        scene.view_settings.view_transform = "Standard"   # GL_UNIVERSE frames: plain sRGB of linear light
    scene.frame_start, scene.frame_end = o["frame_start"], o["frame_end"]
    scene.render.fps, scene.render.fps_base = o["fps"], 1.0
    for key, value in b.lighting.items():
        setattr(g, key, value)
    g.photometry = "physical" if o["preset"] == "solar_system" else "report"
    g.version = state.STATE_VERSION
    g.preset = o["preset"]
    g.build_id = uuid.uuid4().hex
    g.date = o["date"]
    g.epoch_jd = o["jd_tdb"]
    g.days_per_frame = o["days_per_frame"]
    g.epoch_frame = o["epoch_frame"]
    g.scale, g.focus = o["scale"], o["focus"]
    g.tolerance_px, g.key_budget = o["tolerance_px"], o["key_budget"]
    g.build_fps, g.textures, g.texture_size = o["fps"], o["textures"], o["texture_size"]
    g.collection = coll
    for idblock in [coll] + b.made:
        g.owned.add().id = idblock
