"""The date overlay (draw.hud): sized from the frame's height so it reads from 320 x 180 to 4K, composited
onto rendered pixels, and drawn in the viewport when scene.gl_universe.show_hud is on."""
import numpy as np
import pytest

pytestmark = pytest.mark.gpu


def _digit_rows(cov):
    """Rows (px) that hold ink: the height of a line of digits."""
    return int(np.count_nonzero(cov.max(axis=1) > 0.5))


@pytest.mark.parametrize("width, height", [(320, 180), (1280, 720), (3840, 2160)])
def test_the_overlay_scales_with_the_height_and_fits_the_corner(gpu_ready, width, height):
    from gluniverse_addon.draw import hud
    lines = ["2024-04-10 18:17:00 UTC", "scale compressed", "1 day/frame", "focus Earth"]
    x0, y0, x1, y1 = hud.box(lines, height)
    assert 0 <= x0 and 0 <= y0 and x1 <= 0.5 * width and y1 <= 0.45 * height     # a corner, not the frame
    x, y, cov = hud.coverage(lines[:1], width, height)
    digits = _digit_rows(cov)
    assert digits >= 6                                          # the smallest frame: digits 6 px or more
    assert digits == pytest.approx(0.7 * hud.font_px(height), rel=0.25)     # cap height ~ 0.7 em
    assert 0.2 < cov.max(axis=0).mean() < 0.95                  # ink and gaps along the line


def test_composite_dims_the_box_and_writes_the_text_in_linear_light(gpu_ready):
    from gluniverse_addon.draw import hud as draw_hud
    from gluniverse_addon.render import hud
    px = np.full((180, 320, 4), 0.5, np.float32)
    lines = ["2024-04-10 18:17:00 UTC"]
    x0, y0, cov = draw_hud.coverage(lines, 320, 180)
    out = hud.composite(px.copy(), lines, (x0, y0, cov))
    box = out[y0:y0 + cov.shape[0], x0:x0 + cov.shape[1], 0]
    want = 0.5 * hud.BACKDROP * (1 - cov) + hud.TEXT * cov
    assert np.allclose(box, want, atol=1e-6)
    outside = np.ones(out.shape[:2], bool)
    outside[y0:y0 + cov.shape[0], x0:x0 + cov.shape[1]] = False
    assert np.all(out[outside] == 0.5)


def test_the_viewport_shows_the_overlay_when_asked(gpu_ready):
    import bpy
    import gpu
    from gluniverse_addon import registration
    from gluniverse_addon.draw import viewport
    from gluniverse_addon.scene import build_scene
    registration.register()
    try:
        scene = build_scene("solar_system", frame_end=3)
        dg = scene.view_layers[0].depsgraph
        w, h = 320, 180
        view = np.linalg.inv(np.array(scene.camera.matrix_world))
        window = np.array(scene.camera.calc_matrix_camera(dg, x=w, y=h))

        def shown():
            off = gpu.types.GPUOffScreen(w, h, format="RGBA32F")
            try:
                with off.bind():
                    fb = gpu.state.active_framebuffer_get()
                    fb.clear(color=(0, 0, 0, 0), depth=1.0)
                    viewport._draw_composited(scene, dg, view, window)
                    buf = fb.read_color(0, 0, w, h, 4, 0, "FLOAT")
            finally:
                off.free()
            buf.dimensions = w * h * 4
            return np.asarray(buf, dtype=np.float32).reshape(h, w, 4)[..., :3]
        plain = shown()
        scene.gl_universe.show_hud = True
        with_hud = shown()
        rows, cols = np.nonzero(np.any(np.abs(with_hud - plain) > 1e-3, axis=2))   # rows from the bottom
        assert rows.size > 100 and rows.max() < 0.3 * h and cols.max() < 0.5 * w
        assert np.count_nonzero(with_hud[rows, cols].min(axis=1) > 0.8) > 50     # white text
        dimmed = with_hud[rows, cols].max(axis=1) < plain[rows, cols].max(axis=1)
        assert np.count_nonzero(dimmed) > 50                                       # and the dimmed box
    finally:
        bpy.ops.wm.read_factory_settings(use_empty=True)
        registration.unregister()
