"""Render the README's pictures (docs/images/*.jpg) with the GL_UNIVERSE engine's own path.

    python scripts/readme_frames.py [--out docs/images]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _shot(scene, body, direction_radii, *, towards=None):
    """Camera `direction_radii` (a body-radius-scaled offset) from `body`, looking at it."""
    from mathutils import Vector
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    objs = body_objects(scene)
    p = objs[body].evaluated_get(dg).matrix_world.translation
    r = objs[body].gl_universe.radius
    cam = scene.camera
    cam.parent = None
    cam.location = p + Vector(direction_radii) * r
    target = p if towards is None else towards
    cam.rotation_euler = (target - cam.location).to_track_quat("-Z", "Y").to_euler()
    cam.data.clip_start = r * 0.01
    dg.update()


def _save(scene, path, width=1280, height=720):
    import numpy as np
    from PIL import Image
    from glsl_reference import colour
    from gluniverse_addon.draw import engine
    px = engine.render_pixels(scene, scene.view_layers[0].depsgraph, width, height, samples=8)
    Image.fromarray(colour.to_8bit(px[::-1, :, :3]).astype(np.uint8)).save(path, quality=88)
    print(path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default=str(ROOT / "docs" / "images"))
    args = p.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    import bpy  # noqa: F401
    from mathutils import Vector
    from gluniverse_addon.draw import gpu_context
    from gluniverse_addon.core import shadows
    from gluniverse_addon.scene import aims, build_scene
    gpu_context.ensure()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scene = build_scene("solar_system", date="2024-04-08T18:17:00Z")
    scene.gl_universe.show_orbits = scene.gl_universe.show_labels = True
    _save(scene, out / "system.jpg")
    eclipse = shadows.nearest_eclipse("2024-04-08", "solar")
    _, when = aims.eclipse_date("2024-04-08", "solar")
    scene = build_scene("solar_system", date=when, scale="true", focus="Earth", frame_end=3)
    scene.gl_universe.show_orbits = scene.gl_universe.show_labels = False
    aims.eclipse(scene, eclipse, distance_radii=0.6)
    _save(scene, out / "eclipse_2024.jpg")
    scene = build_scene("solar_system", date="2017-10-16T00:00:00Z", frame_end=3)
    _shot(scene, "Saturn", (-2.5, -4.5, 1.6))
    _save(scene, out / "saturn_2017.jpg")
    scene = build_scene("solar_system", date="2024-06-21T06:00:00Z", scale="true", focus="Earth", frame_end=3)
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    sun = body_objects(scene)["Sun"].evaluated_get(dg).matrix_world.translation
    to_sun = sun.normalized()                 # the Earth is at the origin (the focus)
    side = to_sun.cross(Vector((0.0, 0.0, 1.0))).normalized()
    _shot(scene, "Earth", tuple((to_sun * 0.55 + side * 0.85 + Vector((0, 0, 0.25))).normalized() * 2.6))
    _save(scene, out / "earth_limb.jpg")
    earth = Vector((0.0, 0.0, 0.0))
    _shot(scene, "Sun", tuple((earth - sun).normalized() * 4.0))
    _save(scene, out / "sun.jpg")


if __name__ == "__main__":
    main()
