"""Eclipse shadows in GL_UNIVERSE frames: the Moon's umbra lands on NASA's point of greatest eclipse
on the displayed globe, in compressed and true scale; the Earth's shadow darkens the Moon in a lunar
eclipse.  Brightness is compared with the same frame drawn without shadows."""
import numpy as np
import pytest

pytestmark = pytest.mark.gpu
# NASA/GSFC (Espenak), tests/test_eclipses.py: greatest eclipse 2024-04-08 18:18:29 TD,
# 25 deg 17.2' N, 104 deg 08.3' W; TD - UT = 69.1 s (Delta-T) gives 18:17:20 UT.
GREATEST_2024_UTC = "2024-04-08T18:17:20Z"
POINT_2024 = (25 + 17.2 / 60, -(104 + 8.3 / 60))
W, H = 320, 180


def surface(lat, lon):
    a, c = 6378.1366, 6356.7519                 # IAU Earth radii (bodies.toml), geodetic latitude
    e2 = 1 - (c / a) ** 2
    p, l = np.radians(lat), np.radians(lon)
    n = a / np.sqrt(1 - e2 * np.sin(p) ** 2)
    return np.array([n * np.cos(p) * np.cos(l), n * np.cos(p) * np.sin(l), n * (1 - e2) * np.sin(p)])


def frames(scene, body, aim_km, distance_radii):
    """(with shadows, without, pixel of aim_km on the body): a camera looking at that point."""
    from mathutils import Matrix, Vector
    from gluniverse_addon.draw import engine, shadow_state
    from gluniverse_addon.scene import aims, body_objects
    dg = scene.view_layers[0].depsgraph
    ob = body_objects(scene)[body]
    g = ob.gl_universe
    world = Matrix(ob.evaluated_get(dg).matrix_world)
    target = world @ Vector(aim_km / np.array(g.true_radii_km) * np.array(g.radii))
    aims.look_down_at(scene, target, (target - world.translation).normalized(), g.radius, distance_radii)
    dg.update()
    lit = engine.render_pixels(scene, dg, W, H)
    saved = shadow_state.blocks
    shadow_state.blocks = lambda *a, **k: {}
    try:
        unshadowed = engine.render_pixels(scene, dg, W, H)
    finally:
        shadow_state.blocks = saved
    return lit[..., :3], unshadowed[..., :3], (H // 2, W // 2)


@pytest.mark.parametrize("options", [dict(scale="compressed"), dict(scale="true", focus="Earth")])
def test_the_umbra_falls_on_nasas_point_of_greatest_eclipse(gpu_ready, options):
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", date=GREATEST_2024_UTC, textures=False, frame_end=3, **options)
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
    lit, bare, (r, c) = frames(scene, "Earth", surface(*POINT_2024), 1.0)
    lum = lit @ [0.2126, 0.7152, 0.0722]
    bare_lum = bare @ [0.2126, 0.7152, 0.0722]
    ratio = lum / np.maximum(bare_lum, 1e-6)
    assert bare_lum[r, c] > 0.5                           # day side: sunlit without the Moon
    assert ratio[r, c] < 0.25                             # in the umbra only the ambient terms remain
    # The penumbra is thousands of km wide: the frame (one Earth radius across) darkens towards the
    # centre and no pixel gets brighter.
    assert ratio[r, :].max() <= 1.0 + 1e-5
    assert ratio[r, 0] > ratio[r, c]


def test_the_earths_shadow_darkens_the_moon_in_a_lunar_eclipse(gpu_ready):
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", date="2025-03-14T06:58:43Z", textures=False, frame_end=3,
                        scale="true", focus="Moon")
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
    # Aim at the Moon's point facing the Earth (its body-frame +x points roughly at the Earth).
    lit, bare, (r, c) = frames(scene, "Moon", np.array([1737.4, 0.0, 0.0]), 3.0)
    lum, bare_lum = lit @ [0.2126, 0.7152, 0.0722], bare @ [0.2126, 0.7152, 0.0722]
    disc = bare_lum > 0.2
    assert disc.sum() > 500
    assert np.median(lum[disc] / bare_lum[disc]) < 0.25


def test_eclipse_frame_matches_the_ray_traced_reference(gpu_ready, monkeypatch):
    """True scale at the 2024 greatest eclipse, a close-up of the umbra: the GL frame (shadow from
    shadows.glsl at each fragment) against the exact ray tracer (analytic ellipsoids, the float64
    reference's overlap at each hit point), both on the same geometric positions (no light-time, the
    compact ephemeris), flat textures: interior pixels within 1 sRGB level."""
    import functools
    from gluniverse_addon.core import shadows
    from gluniverse_addon.draw import engine, frame_state
    from gluniverse_addon.draw.scene_draw import light_dict, material_dict
    from gluniverse_addon.scene import body_objects, build_scene
    from glsl_reference import raytrace
    from support.frames import camera, interior, levels
    monkeypatch.setattr(shadows, "shadow_block", functools.partial(shadows.shadow_block, model="kepler_rates",
                                                                    light_time=False))
    scene = build_scene("solar_system", date=GREATEST_2024_UTC, textures=False, frame_end=3, scale="true",
                        focus="Earth", segments=256, rings=128)
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
    scene.gl_universe.show_atmosphere = False               # the 2016 model and the shadow only
    _, _, _ = frames(scene, "Earth", surface(*POINT_2024), 0.6)
    dg = scene.view_layers[0].depsgraph
    gl = levels(engine.render_pixels(scene, dg, W, H, samples=1)[..., :3].astype(np.float64))
    objs = {n: o for n, o in body_objects(scene).items() if n != "Stars"}
    worlds = {n: np.array(w, dtype=np.float64)                # either backend -> rows (4, 4)
              for n, w in frame_state.world_matrices(scene, dg, objs, scene.frame_current).items()}
    bodies = [dict(world=worlds[n], radii=tuple(o.gl_universe.radii), material=material_dict(o),
                   albedo=tuple(o.gl_universe.flat_color), unlit=False,
                   shadow_radius=None if n == "Sun" else shadows.sphere_radius(n) / 1000.0)
              for n, o in objs.items()]
    sun = worlds["Sun"][:3, 3]
    view, proj = camera(scene, dg, W, H)
    g = scene.gl_universe
    sunlight = np.zeros((H, W))
    ref, index = raytrace.render(W, H, view, proj, bodies, light=light_dict(scene, sun),
                                 global_ambient=tuple(g.global_ambient), model=g.shading_model,
                                 sun_radius=695.7, sunlight_out=sunlight)
    earth = [n for n in objs].index("Earth")
    ok = interior(index) & (index == earth)
    assert ok.sum() > 0.5 * W * H and sunlight[ok].min() < 0.05           # the umbra is in view
    diff = np.abs(gl - levels(ref)).max(axis=-1)[ok]
    assert np.mean(diff <= 1) >= 0.995, f"{100 * np.mean(diff <= 1):.2f} % within 1 level, worst {diff.max()}"
