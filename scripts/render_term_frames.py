"""Reference frames of the new lighting terms for docs/phenomena.md (not the GL draw path):

- docs/phenomena_saturn.png: Saturn on 2017-10-16 (rings open 26.6 deg), ray-traced with the
  float64 references (glsl_reference.raytrace_rings): the planet's shadow on the rings, the rings'
  shadow on the southern hemisphere, the Cassini Division and the Encke Gap;
- docs/phenomena_earth.png: the Earth's limb with the GLSL atmosphere (glsl_reference.gpu.terms), the Sun
  90 deg to the right: blue day limb, red at the terminator, nothing on the night side;
- docs/phenomena_earth_limb.png: a close-up of the day limb 10 deg from the terminator;
- docs/phenomena_sun.png: the Sun's disc with the GLSL limb darkening and the glare sprite.

    .venv/bin/python scripts/render_term_frames.py [--out docs]
"""
import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from glsl_reference import colour  # noqa: E402
from test_terms_gpu import _look_at as look_at, _perspective as perspective  # noqa: E402  (one camera helper)


def srgb8(linear):
    return colour.to_8bit(linear)[::-1]        # row 0 of the arrays is the bottom


def saturn(width, height):
    from glsl_reference import raytrace_rings
    from gluniverse_addon.core import ephemeris, rings, timescale
    jd = timescale.utc_to_tdb(timescale.parse_utc("2017-10-16T00:00:00Z"))
    n = rings.pole(jd)
    sun = -ephemeris.position("Saturn", jd).reshape(3)
    sun /= np.linalg.norm(sun)
    side = np.cross(n, sun)
    side /= np.linalg.norm(side)
    look = np.cos(np.radians(50)) * sun + np.sin(np.radians(50)) * side
    look -= (look @ n) * n
    look /= np.linalg.norm(look)
    eye = (np.cos(np.radians(20)) * look + np.sin(np.radians(20)) * n) * 600_000.0
    a, c, r_in, r_out = rings.radii_km()
    e1 = np.cross(n, [1.0, 0, 0])
    e1 /= np.linalg.norm(e1)
    world = np.eye(4)
    world[:3, :3] = np.stack([e1, np.cross(n, e1), n], axis=1)
    body = dict(world=world, radii=(a, a, c), albedo=(0.85, 0.78, 0.6),
                material=dict(emissive=(0, 0, 0), ambient=(1, 1, 1), diffuse=(1, 1, 1), specular=(0, 0, 0),
                              shininess=12.0))
    light = dict(position=sun, ambient=(0, 0, 0), color=(1, 1, 1), kc=1.0, kl=0.0, kq=0.0, directional=True)
    rg = dict(centre=np.zeros(3), pole=n, a=a, c=c, r_in=r_in, r_out=r_out,
              sun_radius=4.65e-3 * ephemeris.AU_KM / np.linalg.norm(ephemeris.position("Saturn", jd)))
    img, _ = raytrace_rings.render(width, height, look_at(eye, np.zeros(3), n),
                                   perspective(30, width / height, 1e3, 2e6), [body], 0, rg, rings.profile(),
                                   light=light, global_ambient=(0.01, 0.01, 0.01))
    return img


def earth(width, height, close_up=False):
    from glsl_reference.gpu import terms as gpu_terms
    from gluniverse_addon.core import atmosphere
    from glsl_reference import raytrace
    atm = atmosphere.EARTH
    R = atm["radius"]
    if close_up:      # the limb 10 deg on the day side of the terminator, 1.2 deg field (~480 km)
        eye = np.array([0.0, -3.6 * R, 0.0])
        k = np.sqrt(1 - (R / 3.6 / R) ** 2)                     # the tangent point seen from the eye
        q = (R + 40.0) * np.array([k * np.cos(np.radians(80)), -R / (3.6 * R), k * np.sin(np.radians(80))])
        view, fov = look_at(eye, q, np.array([0.0, 0.0, 1.0])), 1.2
    else:
        eye = np.array([-0.4 * R, -3.6 * R, 0.3 * R])
        view, fov = look_at(eye, np.array([0.15 * R, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])), 40.0
    origin, dirs = raytrace.camera_rays(width, height, view, perspective(fov, width / height, 1.0, 1e6))
    d = dirs.reshape(-1, 3)
    o = np.broadcast_to(origin, d.shape)
    sun = np.array([1.0, 0.0, 0.0])
    block = atmosphere.pack(atm, 16)
    lut = atmosphere.transmittance_lut(atm)
    sky = gpu_terms.atmosphere(o, d, sun, block, lut)
    through = gpu_terms.atmosphere_transmittance(o, d, block)
    # the ground: Lambert, albedo 0.3, lit through the atmosphere's optical depth to the Sun
    b = d @ origin
    disc = b * b - (origin @ origin - R * R)
    t = np.where(disc >= 0, -b - np.sqrt(np.maximum(disc, 0)), np.inf)
    hit = np.isfinite(t) & (t > 0)
    P = origin + d[hit] * t[hit][:, None]
    N = P / np.linalg.norm(P, axis=1, keepdims=True)
    mu0 = N @ sun
    col = atmosphere.columns(np.full(P.shape[0], R), np.maximum(mu0, 0.0),
                             -R * np.maximum(mu0, 0) + np.sqrt(R * R * (np.maximum(mu0, 0) ** 2 - 1) + atm["top"] ** 2),
                             R, (atm["rayleigh_height"], atm["mie_height"]))
    sun_t = np.exp(-(np.outer(col[:, 0], atm["rayleigh"]) + atm["mie_extinction"] * col[:, 1:2]))
    ground = np.zeros_like(sky)
    ground[hit] = 0.3 * np.maximum(mu0, 0.0)[:, None] * sun_t * through[hit]
    return (3.0 * (sky + ground)).reshape(height, width, 3)          # exposure 3


def sun_disc(width, height):
    from glsl_reference.gpu import terms as gpu_terms
    from gluniverse_addon.core import limb
    radius = 4.65e-3
    y, x = np.mgrid[0:height, 0:width]
    scale = 2.6 * radius / height                            # rad per pixel: the disc fills 75 % of the height
    theta = np.hypot(x - width / 2 + 0.5, y - height / 2 + 0.5) * scale
    rho = np.minimum(theta / radius, 1.0)
    block = limb.pack(radius, glare_strength=0.05, glare_extent=4.0)
    f = gpu_terms.limb(np.sqrt(1 - rho.ravel() ** 2), block).reshape(height, width, 3)
    glare = gpu_terms.glare(theta.ravel(), block).reshape(height, width, 1)
    inside = (theta < radius)[..., None]
    return np.where(inside, 0.7 * f, 0.7 * glare * np.ones(3))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(ROOT / "docs"))
    out = Path(ap.parse_args().out)
    import bpy  # noqa: F401  (the gpu module needs it)
    from PIL import Image
    frames = (("saturn", saturn), ("earth", earth), ("earth_limb", lambda w, h: earth(w, h, close_up=True)),
              ("sun", sun_disc))
    for name, fn in frames:
        path = out / f"phenomena_{name}.png"
        Image.fromarray(srgb8(fn(640, 360))).save(path)
        print(path)


if __name__ == "__main__":
    main()
