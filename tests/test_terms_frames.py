"""The rings, the atmosphere and the limb-darkened Sun in GL_UNIVERSE frames, through draw_scene.
Each term is proven on its own against its float64 reference in tests/test_terms_gpu.py; here the
frames must show it where the geometry puts it, and turning it off must remove it."""
import numpy as np
import pytest

pytestmark = pytest.mark.gpu
W, H = 320, 180
LUM = np.array([0.2126, 0.7152, 0.0722])


def aim(scene, body, eye_radii, *, towards_sun=0.0):
    """Camera `eye_radii` body radii from `body`, along the Sun direction rotated 45 deg about +z
    (`towards_sun` = 1 puts it on the Sun's line), looking at the body's centre."""
    from mathutils import Quaternion, Vector
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    objs = body_objects(scene)
    p = objs[body].evaluated_get(dg).matrix_world.translation
    sun = objs["Sun"].evaluated_get(dg).matrix_world.translation
    d = (sun - p).normalized()
    side = Quaternion((0, 0, 1), np.radians(45)) @ d
    direction = (d * towards_sun + side * (1 - towards_sun) + Vector((0, 0, 0.25))).normalized()
    r = objs[body].gl_universe.radius
    cam = scene.camera
    cam.parent = None
    cam.location = p + direction * r * eye_radii
    cam.rotation_euler = (p - cam.location).to_track_quat("-Z", "Y").to_euler()
    cam.data.clip_start, cam.data.clip_end = r * 0.01, r * 1e4
    dg.update()
    return dg


def frame(scene, dg):
    from gluniverse_addon.draw import engine
    return engine.render_pixels(scene, dg, W, H, samples=1)[..., :3].astype(np.float64)


def body_mask(scene, dg, body, shrink=0.97):
    """Pixels inside the body's (spherical) disc, projected independently of the draw code."""
    from gluniverse_addon.scene import body_objects
    from support.frames import camera
    view, proj = camera(scene, dg, W, H)
    ob = body_objects(scene)[body]
    c = np.append(np.array(ob.evaluated_get(dg).matrix_world.translation), 1.0)
    cv = view @ c
    clip = proj @ cv
    x, y = (clip[0] / clip[3] + 1) * W / 2, (clip[1] / clip[3] + 1) * H / 2
    rad = ob.gl_universe.radii[2] / -cv[2] * proj[1, 1] * H / 2 * shrink    # the polar radius: inside
    yy, xx = np.mgrid[0:H, 0:W] + 0.5
    return (xx - x) ** 2 + (yy - y) ** 2 < rad ** 2


def aim_saturn(scene, eye_radii, elevation_deg):
    """Camera at the Sun's azimuth about Saturn's pole, `elevation_deg` above the ring plane (below the
    Sun's 26.7 deg in 2017, so the rings' shadow shows on the globe below the rings)."""
    from mathutils import Vector
    from gluniverse_addon.scene import body_objects
    dg = scene.view_layers[0].depsgraph
    objs = body_objects(scene)
    m = np.array(objs["Saturn"].evaluated_get(dg).matrix_world, dtype=np.float64)
    p, pole = m[:3, 3], m[:3, 2] / np.linalg.norm(m[:3, 2])
    d = np.array(objs["Sun"].evaluated_get(dg).matrix_world.translation) - p
    flat = d - (d @ pole) * pole
    flat /= np.linalg.norm(flat)
    e = np.radians(elevation_deg)
    direction = flat * np.cos(e) + pole * np.sin(e)
    r = objs["Saturn"].gl_universe.radius
    cam = scene.camera
    cam.parent = None
    cam.location = Vector(p + direction * r * eye_radii)
    cam.rotation_euler = (Vector(p) - cam.location).to_track_quat("-Z", "Y").to_euler()
    cam.data.clip_start, cam.data.clip_end = r * 0.01, r * 1e4
    dg.update()
    return dg


def rings_in_front(scene, dg):
    """Pixels whose ray meets the ring annulus (74,491-136,775 km, PDS) on the camera's side of Saturn."""
    from glsl_reference import raytrace
    from gluniverse_addon.scene import body_objects
    from support.frames import camera
    view, proj = camera(scene, dg, W, H)
    origin, dirs = raytrace.camera_rays(W, H, view, proj)
    ob = body_objects(scene)["Saturn"]
    m = np.array(ob.evaluated_get(dg).matrix_world, dtype=np.float64)
    centre, pole = m[:3, 3], m[:3, 2] / np.linalg.norm(m[:3, 2])
    per_km = ob.gl_universe.radii[0] / ob.gl_universe.true_radii_km[0]
    t = ((centre - origin) @ pole) / (dirs @ pole)
    hit = origin + dirs * t[..., None]
    r = np.linalg.norm(hit - centre, axis=-1) / per_km
    return (t > 0) & (t < np.linalg.norm(centre - origin)) & (r > 74_491) & (r < 136_775)


@pytest.mark.parametrize("date, shadowed", [("2017-10-16T00:00:00Z", True), ("2025-05-06T12:00:00Z", False)])
def test_rings_and_their_shadow_on_saturn(gpu_ready, date, shadowed):
    """2017: the Sun 26.7 deg above the rings, their shadow lies across the globe; at the 2025-05-06
    equinox the Sun is in the ring plane and there is none (docs/phenomena.md)."""
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", date=date, textures=False, frame_end=3)
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
    dg = aim_saturn(scene, 6.0, elevation_deg=12.0)
    on = frame(scene, dg)
    scene.gl_universe.show_rings = False
    off = frame(scene, dg)
    disc = body_mask(scene, dg, "Saturn") & ~rings_in_front(scene, dg)
    darker = (on @ LUM) < 0.8 * (off @ LUM)
    shadow = np.mean(darker[disc & ((off @ LUM) > 0.05)])
    outside = ~body_mask(scene, dg, "Saturn", shrink=1.05)
    ring_pixels = np.count_nonzero(np.abs(on - off).max(axis=-1)[outside] > 0.02)
    if shadowed:
        assert shadow > 0.03 and ring_pixels > 500
    else:
        assert shadow < 0.005


def test_the_sun_is_darker_at_its_limb_as_published(gpu_ready):
    """The Sun seen from 6 radii: pixel colour at mu (from the projected disc) against the float64 reference
    glsl_reference.limb.sun_colour (a 5772 K blackbody through Neckel & Labs' (1994) rows), within 0.02 of the
    centre's value, per channel; off, the disc is flat."""
    from glsl_reference import limb as ref
    from gluniverse_addon.core import limb
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", textures=False, frame_end=3, scale="true", focus="Earth")
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
    dg = aim(scene, "Sun", 6.0, towards_sun=0.5)
    on = frame(scene, dg)
    from support.frames import camera
    from gluniverse_addon.scene import body_objects
    view, proj = camera(scene, dg, W, H)
    sun = body_objects(scene)["Sun"]
    cv = view @ np.append(np.array(sun.evaluated_get(dg).matrix_world.translation), 1.0)
    dist = np.linalg.norm(cv[:3])
    centre_px = (W / 2, H / 2)
    rad_px = np.tan(np.arcsin(sun.gl_universe.radius / dist)) * proj[1, 1] * H / 2
    yy, xx = np.mgrid[0:H, 0:W] + 0.5
    rho = np.hypot(xx - centre_px[0], yy - centre_px[1]) / rad_px
    inside = rho < 0.9
    mu = np.sqrt(1 - np.clip(rho, 0, 1) ** 2)
    want = ref.sun_colour(mu[inside], limb.NECKEL_LABS_1994, limb.SUN_TEMPERATURE_K)
    got = on[inside] / on[inside].max(axis=0) * want.max(axis=0)
    assert np.abs(got - want).max() < 0.02 * want.max()
    scene.gl_universe.limb_darkening = False
    flat = frame(scene, dg)[inside]
    assert np.ptp(flat @ LUM) < 1e-3


def test_the_earth_has_a_blue_day_limb_and_no_night_glow(gpu_ready):
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", textures=False, frame_end=3, scale="true", focus="Earth")
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
    dg = aim(scene, "Earth", 4.0, towards_sun=0.0)
    on = frame(scene, dg)
    scene.gl_universe.show_atmosphere = False
    off = frame(scene, dg)
    glow = on - off
    ring = body_mask(scene, dg, "Earth", shrink=1.03) & ~body_mask(scene, dg, "Earth", shrink=1.0)
    lit = glow[ring].sum(axis=-1) > 1e-3
    assert lit.sum() > 20
    assert np.mean(glow[ring][lit][:, 2] > glow[ring][lit][:, 0]) > 0.8           # blue over red
    assert np.mean(glow[ring].sum(axis=-1) < 1e-4) > 0.2                           # the night side: none


def test_sun_glare_is_outside_the_disc_and_fades(gpu_ready):
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", textures=False, frame_end=3, scale="true", focus="Earth")
    scene.gl_universe.photometry = "report"      # thresholds in the report model's light (docs/lighting.md "Photometry")
    dg = aim(scene, "Sun", 8.0, towards_sun=0.5)
    scene.gl_universe.sun_glare = 0.2
    on = frame(scene, dg) @ LUM
    scene.gl_universe.sun_glare = 0.0
    off = frame(scene, dg) @ LUM
    disc = body_mask(scene, dg, "Sun", shrink=0.98)
    glow = on - off
    assert np.abs(glow[disc]).max() < 1e-6                              # the disc is the Sun's own shader
    near = body_mask(scene, dg, "Sun", shrink=1.3) & ~body_mask(scene, dg, "Sun", shrink=1.05)
    far = body_mask(scene, dg, "Sun", shrink=3.0) & ~body_mask(scene, dg, "Sun", shrink=2.5)
    assert glow[near].mean() > 3 * glow[far].mean() > 0
