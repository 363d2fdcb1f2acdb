"""UV-sphere size against silhouette error and frame time."""
from __future__ import annotations

from benchkit import median_time


def bench_tessellation(rep, quick, plot):
    from gluniverse_addon.scene import build_scene
    from gluniverse_addon.core import sphere
    from gluniverse_addon.draw import engine
    rows, pts = [], []
    base = None
    for seg in ((32, 64, 128) if quick else (32, 48, 64, 96, 128, 192, 256)):
        dev = sphere.silhouette_error(seg, max(32, seg // 2))
        scene = build_scene("heliocentric", textures=False, segments=seg, rings=max(32, seg // 2))
        dg = scene.view_layers[0].depsgraph
        engine.render_pixels(scene, dg, 640, 360)
        t = median_time(lambda: engine.render_pixels(scene, dg, 640, 360), 3 if quick else 5)
        base = base or t
        rows.append((f"{seg} x {max(32, seg // 2)}", f"{dev:.1e}", f"{100 * dev:.2f}", f"{500 * dev:.2f}",
                     f"{t * 1000:.1f}", f"{t / base:.2f}"))
        pts.append((seg, dev))
    rep.table("Tessellation: UV-sphere size against silhouette error and frame time",
              "Silhouette error = worst radial gap between the sphere and its facets, in pixels for a body of "
              "on-screen radius 100 px and 500 px; frame time of the heliocentric scene at 640 x 360 "
              "(GL_UNIVERSE, offscreen + readback).",
              ["segments x rings", "error (x radius)", "px at R = 100 px", "px at R = 500 px", "ms / frame",
               "time vs 32 x 32"], rows,
              "the smallest mesh whose error is under 0.5 px for the largest body at the default camera "
              "(S >= pi sqrt(2 R)), never below the 2016 32 x 32: 60 x 32 for the heliocentric scene; the frame "
              "time barely moves with the mesh on llvmpipe, the error falls as 1/S^2.")
    if plot:
        ax = rep.figure("bench_tessellation.png", "segments", "silhouette error (px)")
        ax.loglog([p[0] for p in pts], [100 * p[1] for p in pts], "o-", label="R = 100 px")
        ax.loglog([p[0] for p in pts], [500 * p[1] for p in pts], "s-", label="R = 500 px")
        ax.axhline(0.5, color="grey", lw=0.8)
        ax.legend()
