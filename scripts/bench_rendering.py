"""Frames per second of Workbench, GL_UNIVERSE and EEVEE on the same scene."""
from __future__ import annotations

from benchkit import median_time


def bench_rendering(rep, quick, plot):
    import bpy
    from gluniverse_addon import registration
    from gluniverse_addon.scene import build_scene
    registration.register()
    scene = build_scene("heliocentric")
    bpy.context.window.scene = scene
    scene.render.resolution_x, scene.render.resolution_y = (320, 180) if quick else (640, 360)
    scene.render.resolution_percentage = 100
    eevee = "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in bpy.types.RenderSettings.bl_rna.properties[
        "engine"].enum_items.keys() else "BLENDER_EEVEE"
    rows, fps = [], {}
    for label, engine_id in (("Workbench (baseline)", "BLENDER_WORKBENCH"), ("GL_UNIVERSE", "GL_UNIVERSE"),
                             ("EEVEE", eevee)):
        scene.render.engine = engine_id
        if engine_id == eevee:
            scene.eevee.taa_render_samples = 1
        bpy.ops.render.render(scene=scene.name)                  # warm-up: shader compilation
        frames = iter(range(2, 100))
        t = median_time(lambda: (scene.frame_set(next(frames)), bpy.ops.render.render(scene=scene.name)),
                        2 if quick else 5)
        fps[label] = 1 / t
    for label, f in fps.items():
        rows.append((label, f"{f:.1f}", f"{f / fps['Workbench (baseline)']:.2f}"))
    rep.headline["gl_fps"] = fps["GL_UNIVERSE"]
    rep.headline["render_res"] = f"{scene.render.resolution_x}x{scene.render.resolution_y}"
    rep.table("Rendering: frames per second, same scene and resolution",
              f"heliocentric scene, {scene.render.resolution_x} x {scene.render.resolution_y}, bpy.ops.render.render "
              "per frame after one warm-up frame (EEVEE at 1 sample).",
              ["engine", "frames / s", "vs Workbench"], rows,
              "GL_UNIVERSE for the report's lighting; EEVEE and Cycles remain available through the node "
              "materials the builder also makes.")
    if plot:
        ax = rep.figure("bench_rendering.png", "engine", "frames / s")
        ax.bar(list(fps), list(fps.values()))
