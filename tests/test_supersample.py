"""Edge-masked supersampling (draw/supersample.py): the mask holds every pixel whose samples differ, the
frame is the jittered average there and the one-sample frame elsewhere."""

import numpy as np
import pytest

from support.frames import camera

W, H = 240, 135


def _layer(scene, view, proj, jitter=(0.0, 0.0)):
    """The layer in front of the sky (bodies and terms, no overlays) of one pass, premultiplied, row 0 at
    the bottom."""
    import gpu
    from gluniverse_addon.draw import antialias
    from gluniverse_addon.draw.scene_draw import draw_scene
    off = gpu.types.GPUOffScreen(W, H, format="RGBA32F")
    try:
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 0.0), depth=1.0)
            draw_scene(scene, scene.view_layers[0].depsgraph, view, antialias.jitter_projection(proj, jitter),
                       sky_layer=False, overlay_layer=False)
            buf = fb.read_color(0, 0, W, H, 4, 0, "FLOAT")
    finally:
        off.free()
    buf.dimensions = W * H * 4
    return np.asarray(buf, dtype=np.float32).reshape(H, W, 4).astype(np.float64)


def _look(scene, target, offset):
    from mathutils import Vector
    scene.camera.location = Vector(target) + Vector(offset)
    scene.camera.rotation_euler = (-Vector(offset)).to_track_quat("-Z", "Y").to_euler()
    scene.view_layers[0].depsgraph.update()


def _body(scene, name):
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    return body_objects(scene)[name].evaluated_get(dg).matrix_world.translation.copy()


def _case(name):
    from gluniverse_addon.scene import build_scene
    if name.startswith("heliocentric"):
        scene = build_scene("heliocentric", textures=False)
        scene.frame_set(30)
        if name == "heliocentric overview":
            scene.camera.location, scene.camera.rotation_euler = (0, -120, 90), (0.93, 0, 0)
        elif name == "heliocentric Earth and Moon":
            _look(scene, _body(scene, "Earth"), (-6.0, -10.0, 3.0))
        elif name == "heliocentric ortho":
            scene.camera.location, scene.camera.rotation_euler = (0, -120, 90), (0.93, 0, 0)
            scene.camera.data.type = "ORTHO"
            scene.camera.data.ortho_scale = 90.0
        elif name == "heliocentric Jupiter through the near plane":
            radius = scene.objects["Jupiter"].gl_universe.radii[0]
            _look(scene, _body(scene, "Jupiter"), (0.0, -1.6 * radius, 0.4 * radius))
            scene.camera.data.clip_start = 0.8 * radius                # the near plane cuts the sphere
            scene.camera.location.x += 0.5 * radius                    # the limb off the frame's side
    else:
        scale = "true" if "true" in name else "compressed"
        scene = build_scene("solar_system", textures=False, scale=scale, date="2017-10-01")
        scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
        g = scene.gl_universe
        g.show_orbits = g.show_labels = g.show_markers = False
        if "Saturn" in name:
            saturn = _body(scene, "Saturn")
            radius = scene.objects["Saturn"].gl_universe.radii[0]
            offset = (2.0, -5.0, 1.6) if "above" in name else (0.3, -6.0, 0.05)
            _look(scene, saturn, tuple(radius * k for k in offset))
    scene.view_layers[0].depsgraph.update()
    return scene


def _flat_identities(scene):
    """Every body one flat emissive colour of its own (no diffuse, specular or ambient light, no limb
    darkening, atmosphere or glare): the only differences between passes are then which surface a sample
    sees, i.e. the edges."""
    from gluniverse_addon.scene import body_objects
    g = scene.gl_universe
    g.limb_darkening, g.show_atmosphere, g.sun_glare = False, False, 0.0
    for i, ob in enumerate(body_objects(scene).values()):
        b = ob.gl_universe
        b.flat_color = (1.0, 1.0, 1.0)
        b.ambient = b.diffuse = b.specular = (0.0, 0.0, 0.0)
        b.emissive = (0.2 + 0.8 * ((0.37 * i) % 1.0), 0.2 + 0.8 * ((0.59 * i) % 1.0), 0.2 + 0.8 * ((0.73 * i) % 1.0))


CASES = ["heliocentric overview", "heliocentric Earth and Moon", "heliocentric ortho",
         "heliocentric Jupiter through the near plane", "solar_system compressed", "solar_system true scale",
         "solar_system Saturn from above the ecliptic", "solar_system Saturn from the ecliptic"]


@pytest.mark.gpu
@pytest.mark.parametrize("name", CASES)
def test_every_pixel_whose_samples_differ_is_in_the_edge_mask(gpu_ready, name):
    """16 jittered passes against the centred one, each body one flat colour: wherever a sample sees another
    surface than the pixel's centre, the pixel is in the mask."""
    from gluniverse_addon.draw import antialias, supersample
    scene = _case(name)
    _flat_identities(scene)
    dg = scene.view_layers[0].depsgraph
    view, proj = camera(scene, dg, W, H)
    quads = supersample.scene_quads(scene, dg, view, proj, W, H, scene.frame_current)
    mask = supersample.mask_pixels(quads, W, H)
    centre = _layer(scene, view, proj)
    differs = np.zeros((H, W), dtype=bool)
    for dx, dy in antialias.offsets_px(16):
        differs |= np.abs(_layer(scene, view, proj, (2 * dx / W, 2 * dy / H)) - centre).max(axis=-1) > 0.02
    missed = differs & ~mask
    assert differs.sum() > 20, "the case shows edges"
    assert not missed.any(), f"{missed.sum()} of {differs.sum()} differing pixels outside the mask, e.g. " \
                             f"{np.argwhere(missed)[:5].tolist()}"
    if name in ("heliocentric overview", "heliocentric Earth and Moon", "solar_system Saturn from above the ecliptic"):
        assert mask.mean() < 0.25, f"the mask holds {100 * mask.mean():.1f} % of the frame"


@pytest.mark.gpu
def test_engine_frame_is_the_jittered_average_at_the_edges_and_the_centred_frame_elsewhere(gpu_ready):
    """At the mask: the average of the jittered passes of what is in front of the sky (premultiplied),
    over the sky drawn once; elsewhere the one-sample frame."""
    import gpu
    from gluniverse_addon.draw import antialias, engine, frame_state, supersample
    from gluniverse_addon.draw.scene_draw import draw_scene
    from gluniverse_addon.scene import build_scene
    scene = build_scene("heliocentric")                       # textures, the catalogue sky, overlays
    scene.frame_set(30)
    dg = scene.view_layers[0].depsgraph
    proj = np.array(scene.camera.evaluated_get(dg).calc_matrix_camera(dg, x=W, y=H), dtype=np.float64)
    view = np.linalg.inv(frame_state.camera_world(scene, dg, scene.frame_current))
    off = gpu.types.GPUOffScreen(W, H, format="RGBA32F")

    def draw(background, jitter=(0.0, 0.0), **layers):
        with off.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=background, depth=1.0)
            draw_scene(scene, dg, view, antialias.jitter_projection(proj, jitter), **layers)
            buf = fb.read_color(0, 0, W, H, 4, 0, "FLOAT")
        buf.dimensions = W * H * 4
        return np.asarray(buf, dtype=np.float32).reshape(H, W, 4).astype(np.float64)
    try:
        layer = antialias.render_supersampled(lambda j: draw((0.0, 0.0, 0.0, 0.0), j, sky_layer=False), W, H, 4)
        sky = draw((0.0, 0.0, 0.0, 1.0), scene_layer=False, overlay_layer=False)[..., :3]
        centred = draw((0.0, 0.0, 0.0, 1.0))[..., :3]
    finally:
        off.free()
    expected_edges = layer[..., :3] + (1.0 - layer[..., 3:]) * sky
    mask = supersample.mask_pixels(supersample.scene_quads(scene, dg, view, proj, W, H, scene.frame_current), W, H)
    frame = engine.render_pixels(scene, dg, W, H, samples=4)[..., :3]
    assert 50 < mask.sum() < 0.3 * W * H
    np.testing.assert_allclose(frame[mask], expected_edges[mask], atol=1e-5)
    np.testing.assert_allclose(frame[~mask], centred[~mask], atol=1e-5)
    assert np.abs(frame - engine.render_pixels(scene, dg, W, H, samples=1)[..., :3]).max() > 0.05


def test_disjoint_rects_cover_the_union_of_the_boxes_once():
    from gluniverse_addon.draw import supersample
    rng = np.random.default_rng(3)
    w, h = 97, 61
    for _ in range(20):
        k = int(rng.integers(1, 9))
        lo = rng.uniform(-1.2, 1.0, size=(k, 2))
        hi = lo + rng.uniform(0.01, 1.2, size=(k, 2))
        quads = np.concatenate([np.array([[a[0], a[1]], [b[0], a[1]], [b[0], b[1]], [a[0], a[1]], [b[0], b[1]],
                                          [a[0], b[1]]]) for a, b in zip(lo, hi)]).astype(np.float32)
        union = np.zeros((h, w), dtype=int)
        for a, b in zip(lo, hi):
            x0, x1 = (np.clip(np.array([np.floor((a[0] + 1) / 2 * w), np.ceil((b[0] + 1) / 2 * w)]), 0, w)
                      .astype(int))
            y0, y1 = (np.clip(np.array([np.floor((a[1] + 1) / 2 * h), np.ceil((b[1] + 1) / 2 * h)]), 0, h)
                      .astype(int))
            union[y0:y1, x0:x1] = 1
        count = np.zeros((h, w), dtype=int)
        for x0, y0, x1, y1 in supersample.disjoint_rects({"pos": quads}, w, h):
            count[y0:y1, x0:x1] += 1
        assert np.array_equal(count, union)
