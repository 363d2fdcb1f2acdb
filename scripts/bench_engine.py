"""Where a GL_UNIVERSE frame's time goes (draw, edge passes, readback, result and file write) against Workbench and EEVEE."""
from __future__ import annotations

import shutil
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from benchkit import camera, median_time


_RESULT_TIMES = {}


def _result_engine():
    """A bench-only render engine: writes given pixels into the render result both ways, timed."""
    import bpy

    class GLU_BENCH_result(bpy.types.RenderEngine):
        bl_idname = "GLU_BENCH_RESULT"
        bl_label = "GL-Universe bench"
        bl_use_preview = False

        def render(self, depsgraph):
            scene = depsgraph.scene
            w, h = scene.render.resolution_x, scene.render.resolution_y
            px = _RESULT_TIMES.get("pixels")
            if px is None or px.shape[:2] != (h, w):
                px = np.random.default_rng(0).random((h, w, 4), dtype=np.float32)
            result = self.begin_result(0, 0, w, h)
            rect = result.layers[0].passes["Combined"].rect
            t0 = time.perf_counter()
            rect.foreach_set(px.ravel())
            t1 = time.perf_counter()
            if _RESULT_TIMES.get("assign", True):
                result.layers[0].passes["Combined"].rect = px.reshape(-1, 4)
            t2 = time.perf_counter()
            _RESULT_TIMES.setdefault("foreach_set", []).append(t1 - t0)
            _RESULT_TIMES.setdefault("assign_ndarray", []).append(t2 - t1)
            self.end_result(result)
    return GLU_BENCH_result


def _draw_kwargs(frame):
    import inspect
    from gluniverse_addon.draw.scene_draw import draw_scene
    return {"frame": frame} if "frame" in inspect.signature(draw_scene).parameters else {}


def _gl_steps(scene, w, h, repeat):
    """Median seconds of the GL frame's parts: draw (until the GPU is done), float readback."""
    import gpu
    from gluniverse_addon.draw.scene_draw import draw_scene
    dg = scene.view_layers[0].depsgraph
    frame = scene.frame_current
    view, proj = camera(scene, dg, w, h, frame)
    kw = _draw_kwargs(frame)
    cpu, draw, read, conv = [], [], [], []
    for _ in range(repeat + 1):
        off = gpu.types.GPUOffScreen(w, h, format="RGBA32F")
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 1.0), depth=1.0)
            t0 = time.perf_counter()
            draw_scene(scene, dg, view, proj, encode_srgb=False, **kw)
            tc = time.perf_counter()
            fb.read_color(0, 0, 1, 1, 4, 0, "FLOAT")               # waits for the draw
            t1 = time.perf_counter()
            buf = fb.read_color(0, 0, w, h, 4, 0, "FLOAT")
            t2 = time.perf_counter()
            buf.dimensions = w * h * 4
            px = np.asarray(buf, dtype=np.float32).reshape(h, w, 4).copy()
            t3 = time.perf_counter()
        off.free()
        cpu.append(tc - t0)
        draw.append(t1 - t0)
        read.append(t2 - t1)
        conv.append(t3 - t2)
    med = lambda v: statistics.median(v[1:])      # noqa: E731  (the first is a warm-up)
    return med(cpu), med(draw), med(read), med(conv), px


def _edge_passes(scene, w, h, repeat):
    """(seconds per edge pass, share of pixels in the edge mask) of the GL frame at the default samples."""
    from gluniverse_addon.draw import engine, supersample
    dg = scene.view_layers[0].depsgraph
    n = scene.gl_universe.aa_samples
    engine.render_pixels(scene, dg, w, h, samples=n)
    t1 = median_time(lambda: engine.render_pixels(scene, dg, w, h, samples=1), repeat)
    tn = median_time(lambda: engine.render_pixels(scene, dg, w, h, samples=n), repeat)
    frame = scene.frame_current
    view, proj = camera(scene, dg, w, h, frame)
    mask = supersample.mask_pixels(supersample.scene_quads(scene, dg, view, proj, w, h, frame), w, h)
    return max(tn - t1, 0.0) / n, float(mask.mean())


def bench_engine(rep, quick, plot):
    import bpy
    from gluniverse_addon import registration
    from gluniverse_addon.scene import build_scene
    registration.register()
    w, h = (640, 360) if quick else (1280, 720)
    repeat = 2 if quick else 5
    scene = build_scene("heliocentric")
    bpy.context.window.scene = scene
    scene.render.resolution_x, scene.render.resolution_y = w, h
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    eevee = "BLENDER_EEVEE_NEXT" if "BLENDER_EEVEE_NEXT" in bpy.types.RenderSettings.bl_rna.properties[
        "engine"].enum_items.keys() else "BLENDER_EEVEE"
    t_cpu, t_draw, t_read, t_conv, px = _gl_steps(scene, w, h, repeat)
    t_edge, mask_share = _edge_passes(scene, w, h, repeat)
    # Result write, both ways, inside a real RenderEngine.render() of the same size.
    cls = _result_engine()
    bpy.utils.register_class(cls)
    try:
        _RESULT_TIMES.clear()
        _RESULT_TIMES["pixels"] = px
        scene.render.engine = cls.bl_idname
        for _ in range(2 if quick else 3):
            bpy.ops.render.render(scene=scene.name)
    finally:
        scene.render.engine = "GL_UNIVERSE"
        bpy.utils.unregister_class(cls)
    t_fe = statistics.median(_RESULT_TIMES["foreach_set"])
    t_as = statistics.median(_RESULT_TIMES["assign_ndarray"])
    tmp = Path(tempfile.mkdtemp(prefix="glu-bench-"))
    g = scene.gl_universe
    gl_default = getattr(g, "aa_samples", 1)
    wb_default = scene.display.render_aa

    def gl_samples(n):
        if hasattr(g, "aa_samples"):
            g.aa_samples = n

    def wb_aa(mode):
        scene.display.render_aa = mode

    configs = [(f"GL_UNIVERSE, {gl_default} samples (default)", "GL_UNIVERSE", lambda: gl_samples(gl_default)),
               ("GL_UNIVERSE, 1 sample", "GL_UNIVERSE", lambda: gl_samples(1)),
               (f"Workbench, render_aa {wb_default} (default)", "BLENDER_WORKBENCH", lambda: wb_aa(wb_default)),
               ("Workbench, no antialiasing", "BLENDER_WORKBENCH", lambda: wb_aa("OFF")),
               ("EEVEE, 1 sample", eevee, lambda: setattr(scene.eevee, "taa_render_samples", 1))]
    whole, save = {}, {}
    for label, engine_id, setup in configs:
        scene.render.engine = engine_id
        setup()
        bpy.ops.render.render(scene=scene.name)                  # warm-up: shader compilation
        frames = iter(range(2, 100))
        n = (1 if quick else 3) if engine_id == eevee else repeat
        whole[label] = median_time(lambda: (scene.frame_set(next(frames)), bpy.ops.render.render(scene=scene.name)), n)
        image = bpy.data.images["Render Result"]
        save[label] = median_time(lambda: image.save_render(str(tmp / "frame.png"), scene=scene), 2)
    gl_samples(gl_default)
    wb_aa(wb_default)
    shutil.rmtree(tmp, ignore_errors=True)
    labels = [c[0] for c in configs]
    gl, gl1, wb, wb1, ee = (whole[k] for k in labels)
    ms = lambda t: f"{t * 1000:.1f}"      # noqa: E731
    rows = [(labels[0], f"{ms(t_draw)} + {gl_default} edge passes of {ms(t_edge)} ({100 * mask_share:.1f} % of "
             "the pixels)", f"{ms(t_read + t_conv)}",
             f"{ms(t_fe)} (rect = ndarray: {ms(t_as)})", ms(save[labels[0]]), ms(gl), "1.00"),
            (labels[1], f"{ms(t_draw)} (CPU {ms(t_cpu)})", ms(t_read + t_conv), ms(t_fe), ms(save[labels[1]]), ms(gl1),
             f"{gl1 / gl:.2f}")]
    for label in labels[2:]:
        rows.append((label, "inside Blender", "inside Blender", "inside Blender", ms(save[label]), ms(whole[label]),
                     f"{whole[label] / gl:.1f}"))
    r_wb, r_ee, r_wb1, r_ee1 = wb / gl, ee / gl, wb1 / gl1, ee / gl1
    rep.headline.update(gl_render_ms=gl * 1000, gl_vs_workbench=r_wb, gl_vs_eevee=r_ee, engine_res=f"{w}x{h}",
                        gl1_vs_workbench1=r_wb1, gl1_vs_eevee=r_ee1, gl_samples=gl_default)
    verdict = lambda r, goal: "met" if r >= goal else "not met"     # noqa: E731
    rep.table(f"Render engines: where a frame's time goes ({w} x {h})",
              f"heliocentric scene; ms, medians. GL_UNIVERSE parts measured apart: draw = draw_scene() into an "
              "RGBA32F offscreen until the GPU is done (CPU = until draw_scene returns), and with antialiasing "
              "one edge pass per sample (draw/supersample.py: (render_pixels at n samples - at 1 sample) / n, "
              "mask, resolve and the first pass's split from the sky included) at the pixels the edge mask holds; "
              f"readback = read_color FLOAT + ndarray ({ms(t_read)} + {ms(t_conv)}); result write = the pixels into "
              "the render result inside a RenderEngine.render() with rect.foreach_set (the engine's way) against "
              "assigning an ndarray to rect; file write = Render Result save_render as PNG. Whole = "
              "bpy.ops.render.render() (with a frame change) after one warm-up. Each engine with its default "
              "antialiasing and with none (EEVEE at 1 sample).",
              ["engine", "draw", "readback", "result write", "file write (PNG)", "whole render()",
               "time vs GL_UNIVERSE default"], rows,
              f"defaults against defaults: GL_UNIVERSE is {r_wb:.1f}x faster than Workbench (goal >= 6x, aim 10x: "
              f"{verdict(r_wb, 6)}) and {r_ee:.1f}x faster than EEVEE at 1 sample (goal >= 20x, aim 30x: "
              f"{verdict(r_ee, 20)}); without antialiasing on either side {r_wb1:.1f}x Workbench "
              f"({verdict(r_wb1, 6)}) and {r_ee1:.1f}x EEVEE ({verdict(r_ee1, 20)}). rect.foreach_set writes the "
              f"result {t_as / max(t_fe, 1e-9):.0f}x faster than assigning the ndarray.")
    if plot:
        ax = rep.figure("bench_engine.png", "engine", "ms per frame")
        ax.bar(range(len(whole)), [v * 1000 for v in whole.values()])
        ax.set_xticks(range(len(whole)), [k.split(" (")[0] for k in whole], rotation=30, fontsize=6)
        ax.set_yscale("log")
