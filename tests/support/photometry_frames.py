"""GL frames of one body alone at a chosen phase angle, and their disc-integrated brightness."""
import math

import numpy as np

AU_KM = 149_597_870.7
LUMINANCE = np.array([0.2126, 0.7152, 0.0722])      # linear sRGB to luminance (ITU-R BT.709)
FILL = 0.8                                          # of the frame's height the disc fills
SPINS = 4          # frames a quarter turn of the body apart, averaged (the maps are not uniform in longitude)


def build(textures=True, date="2024-03-20T03:06:00", segments=96):
    """The solar_system preset in true scale, by default at the March equinox of 2024 (the Sun over the Earth's
    equator, so the views of the Earth from its equatorial plane at every phase angle see the latitudes its map
    is normalised for).  Crescents thinner than the mesh's polygonal limb (1 - cos(pi / segments) of the radius:
    Venus beyond about 175 deg at 96 segments) need more segments."""
    from gluniverse_addon.scene.build import build_scene
    return build_scene("solar_system", date=date, scale="true", focus="Earth", segments=segments, rings=48,
                       textures=textures)



def place_camera(scene, body, alpha_deg, *, distance_radii=400.0, fill=FILL, size=128, toward=None):
    """Show `body` alone (the Sun kept as the light) from `distance_radii` of its radii at phase angle alpha
    (or from the direction of the body `toward`, at the phase angle the date gives), filling `fill` of the
    frame's height; returns (distance in km, vertical field of view in radians)."""
    import mathutils
    from gluniverse_addon.draw import frame_state
    from gluniverse_addon.draw.matrices import ops as M
    from gluniverse_addon.scene import body_objects
    objs = body_objects(scene)
    for name, ob in objs.items():
        ob.hide_render = name not in (body, "Sun")
    dg = scene.view_layers[0].depsgraph
    worlds = frame_state.world_matrices(scene, dg, objs, scene.frame_current + scene.frame_subframe)
    p = np.array(M.point(worlds[body]), dtype=np.float64)
    s = np.array(M.point(worlds["Sun"]), dtype=np.float64) - p
    s /= np.linalg.norm(s)
    pole = np.array(M.column(worlds[body], 2), dtype=np.float64)
    axis = pole - pole.dot(s) * s                 # turn about the pole: the eye stays over the equator
    axis /= np.linalg.norm(axis)
    a = math.radians(alpha_deg)
    e = s * math.cos(a) + np.cross(axis, s) * math.sin(a)          # s turned by alpha about axis
    if toward is not None:
        e = np.array(M.point(worlds[toward]), dtype=np.float64) - p
        e /= np.linalg.norm(e)
    g = objs[body].gl_universe
    radius = float(g.radii[0])
    dist = distance_radii * radius
    cam = scene.camera
    cam.parent = None
    cam.animation_data_clear()
    cam.location = tuple(p + dist * e)
    cam.rotation_euler = mathutils.Vector(tuple(-e)).to_track_quat("-Z", "Z").to_euler()
    half = math.asin(1.0 / distance_radii) / fill
    cam.data.sensor_fit = "VERTICAL"
    cam.data.angle_y = 2.0 * half
    cam.data.clip_start, cam.data.clip_end = 0.5 * dist, 2.0 * dist
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.view_layers[0].update()
    return dist * float(g.true_radii_km[0]) / radius, 2.0 * half


def frame(scene, size=128):
    from gluniverse_addon.draw import engine
    dg = scene.view_layers[0].depsgraph
    return engine.render_pixels(scene, dg, size, size, samples=4)[..., :3].astype(np.float64)


def flux_magnitude(pixels, distance_km, fov, light_scale):
    """-2.5 log10 of the body's flux at 1 AU from the observer, per unit of light_scale: the sum of
    linear luminance times each pixel's solid angle, moved from distance_km to 1 AU."""
    h = pixels.shape[0]
    step = 2.0 * math.tan(0.5 * fov) / h
    flux = float((pixels @ LUMINANCE).sum()) * step * step * (distance_km / AU_KM) ** 2 / light_scale
    return -2.5 * math.log10(flux)


def true_distance_km(scene, name):
    """|body - Sun| in km from the scene's own geometry (not from the code under test's irradiance)."""
    from gluniverse_addon.draw import frame_state
    from gluniverse_addon.draw.matrices import ops as M
    from gluniverse_addon.scene import body_objects
    objs = body_objects(scene)
    frame = scene.frame_current + scene.frame_subframe
    w = frame_state.world_matrices(scene, scene.view_layers[0].depsgraph, objs, frame)
    g = objs[name].gl_universe
    return float(np.linalg.norm(np.subtract(M.point(w[name]), M.point(w["Sun"])))) * g.true_radii_km[0] / g.radii[0]


def phase_from(scene, body, toward):
    """The phase angle (deg) of `body` seen from the direction of `toward` at the scene's frame."""
    from gluniverse_addon.draw import frame_state
    from gluniverse_addon.draw.matrices import ops as M
    from gluniverse_addon.scene import body_objects
    objs = body_objects(scene)
    w = frame_state.world_matrices(scene, scene.view_layers[0].depsgraph, objs,
                                   scene.frame_current + scene.frame_subframe)
    p = np.array(M.point(w[body]))
    s, e = np.array(M.point(w["Sun"])) - p, np.array(M.point(w[toward])) - p
    return math.degrees(math.atan2(np.linalg.norm(np.cross(s, e)), s @ e))


def moon_flux(scene, alpha):
    """(flux magnitude, phase angle) of the Moon seen from the Earth's direction on the day of the lunation
    (quarter-day steps) whose phase angle is nearest alpha: the face the Earth sees, as Allen's law has it."""
    best = None
    for step in range(4 * 30):
        offset = step / 4.0 / scene.gl_universe.days_per_frame
        scene.frame_set(1 + int(offset), subframe=offset - int(offset))
        a = phase_from(scene, "Moon", "Earth")
        if best is None or abs(a - alpha) < abs(best[1] - alpha):
            best = (offset, a)
    offset, a = best
    scene.frame_set(1 + int(offset), subframe=offset - int(offset))
    d, fov = place_camera(scene, "Moon", a, toward="Earth")
    scale = 2.0 ** scene.gl_universe.exposure * (AU_KM / true_distance_km(scene, "Moon")) ** 2
    m = flux_magnitude(frame(scene), d, fov, scale)
    scene.frame_set(1)
    return m, a


def flux(scene, name, alpha, size=128):
    """Mean over SPINS frames (size x size px) of the flux magnitude at 1 AU (per unit of 2^EV / r^2)."""
    from gluniverse_addon.core import bodies
    period_days = 360.0 / abs(bodies.get(name).rotation.w_rate)
    spins = SPINS
    fluxes = []
    for j in range(spins):
        offset = j * period_days / SPINS / scene.gl_universe.days_per_frame
        scene.frame_set(1 + int(offset), subframe=offset - int(offset))
        d, fov = place_camera(scene, name, alpha, size=size)
        scale = 2.0 ** scene.gl_universe.exposure * (AU_KM / true_distance_km(scene, name)) ** 2
        fluxes.append(10 ** (-0.4 * flux_magnitude(frame(scene, size), d, fov, scale)))
    scene.frame_set(1)
    return -2.5 * math.log10(np.mean(fluxes))


def residuals(scene, phases_deg, bodies=None, size=128):
    """{(body, alpha): GL flux magnitude - reference V(1, 1, alpha)} over each reference's range (the rings off:
    Saturn's globe alone, M&H eqs. 11-12); `bodies`: those alone (default: all)."""
    from support import magnitudes
    scene.gl_universe.show_rings = False
    out = {}
    for name, (lo, hi) in magnitudes.RANGES_DEG.items():
        if bodies is not None and name not in bodies:
            continue
        for a in phases_deg:
            a = max(a, lo, 4.0 if name == "Moon" else 0.0)       # the Moon: clear of the Earth's penumbra
            if a <= hi:
                m, a = moon_flux(scene, a) if name == "Moon" else (flux(scene, name, a, size), a)
                out[(name, round(a, 1))] = m - magnitudes.absolute(name, a) \
                    - (magnitudes.h_magnitude(name) - magnitudes._H[name])
    return out


# Saturn with its rings against Mallama & Hilton 2018 eq. 10, which covers phase angles to 6.5 deg and ring openings
# to 27 deg: four oppositions' dates (the rings open 26, 24, 18 and 9 deg to the Sun) and phases the eye reaches
# from the Earth's side.
RING_DATES = ("2017-06-15T00:00:00", "2019-07-09T00:00:00", "2021-08-02T00:00:00", "2023-08-27T00:00:00")
RING_PHASES_DEG = (0.3, 2.0, 5.5)
RING_DISTANCE_RADII = 3000.0      # the phase angle across the rings within 0.05 deg (the surge is ~1 deg wide)


def sub_latitudes(scene):
    """Saturnicentric latitudes (deg) of the Sun and the camera: the ring opening each sees."""
    from gluniverse_addon.draw import frame_state
    from gluniverse_addon.draw.matrices import ops as M
    from gluniverse_addon.scene import body_objects
    objs = body_objects(scene)
    w = frame_state.world_matrices(scene, scene.view_layers[0].depsgraph, objs,
                                   scene.frame_current + scene.frame_subframe)
    p = np.array(M.point(w["Saturn"]))
    pole = np.array(M.column(w["Saturn"], 2))
    pole /= np.linalg.norm(pole)
    out = []
    for v in (np.array(M.point(w["Sun"])) - p, np.array(scene.camera.location) - p):
        out.append(math.degrees(math.asin(pole @ v / np.linalg.norm(v))))
    return tuple(out)


def saturn_ring_fluxes(dates=RING_DATES, phases_deg=RING_PHASES_DEG, size=256, show_rings=True):
    """[(date, alpha, sun latitude, eye latitude, flux magnitude)], each frame Saturn and its rings (or its globe
    alone: show_rings False) from RING_DISTANCE_RADII, the rings' outer edge at 0.9 of the frame's half height."""
    from gluniverse_addon.core import rings
    a, _, _, r_out = rings.radii_km()
    out = []
    for date in dates:
        scene = build(date=date)
        scene.gl_universe.show_rings = show_rings
        for alpha in phases_deg:
            d, fov = place_camera(scene, "Saturn", alpha, distance_radii=RING_DISTANCE_RADII,
                                  fill=0.9 * a / r_out, size=size)
            scale = 2.0 ** scene.gl_universe.exposure * (AU_KM / true_distance_km(scene, "Saturn")) ** 2
            out.append((date, alpha, *sub_latitudes(scene), flux_magnitude(frame(scene, size), d, fov, scale)))
    return out


def saturn_ring_reference(sun_lat, eye_lat, alpha):
    """M&H eq. 10, V(1, 1, alpha) of the globe and the rings (Skyfield's _saturn_magnitude)."""
    from skyfield import magnitudelib as ml
    return float(ml._saturn_magnitude(1.0, 1.0, alpha, sun_lat, eye_lat, rings=True))
