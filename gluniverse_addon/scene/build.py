"""build_scene() and frame_to_jd(): the presets as Blender data.

No bpy.ops and no UI context: the same call works from an operator, a script,
`blender --background` and pytest.
"""
from __future__ import annotations

import bpy

from . import classic_scene, lights, props, solar_scene
from .builder import Builder
from .options import PRESETS, validate  # noqa: F401  (PRESETS is part of the package's API)
from .ownership import OWNED, body_objects, collection_name, find_scene, reset_material  # noqa: F401
from .ownership import scene_and_collection
from .solar_scene import exact_translations  # noqa: F401

EPOCH_KEY = "gl_universe_epoch_jd_tdb"
DAYS_KEY = "gl_universe_days_per_frame"


def frame_to_jd(scene, frame) -> float:
    """TDB Julian date shown at `frame` (float64; frames may be fractional)."""
    if EPOCH_KEY not in scene:
        raise ValueError(f"scene: {scene.name!r} was not built by GL-Universe")
    return float(scene[EPOCH_KEY]) + (float(frame) - scene.frame_start) * float(scene[DAYS_KEY])


def build_scene(preset, **options) -> "bpy.types.Scene":
    """Build (or rebuild) a preset as a Blender scene and return it.

    preset: "geocentric", "heliocentric" (the 2016 scenes) or "solar_system".
    options: date, days_per_frame, frame_start, frame_end, fps, scale ("classic" |
    "compressed" | "true"), focus, segments, rings, tolerance_px, textures.
    Bad options raise ValueError naming the option before anything changes.
    """
    opts = validate(preset, options)
    props.ensure_registered()
    scene, coll = scene_and_collection(preset)
    scene.frame_start, scene.frame_end = opts["frame_start"], opts["frame_end"]
    scene.render.fps, scene.render.fps_base = opts["fps"], 1.0
    scene.render.resolution_x, scene.render.resolution_y = 1280, 720
    scene.view_settings.view_transform = "Standard"   # GL_UNIVERSE frames: plain sRGB of linear light
    scene.gl_universe.preset = preset
    b = Builder(scene, coll, opts)
    if preset == "solar_system":
        days = solar_scene.build(b)
    else:
        days = classic_scene.build(b, preset)
    scene[EPOCH_KEY] = float(opts["jd_tdb"])
    scene[DAYS_KEY] = float(days)
    scene["gl_universe_options"] = repr({k: v for k, v in opts.items()})
    objs = body_objects(scene)
    sun = objs.get("Sun")
    if sun is not None:
        lights.add_sun_lights(b, sun, {n: o for n, o in objs.items() if n not in ("Sun", "Stars")})
    scene.frame_set(scene.frame_start)
    return scene
