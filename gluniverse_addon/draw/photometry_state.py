"""What the physical photometry needs each frame (core.photometry): every body's GluPhotometry block with
its albedo scale and light scale (exposure times the true irradiance), the exposure itself (fixed, or
metered on the brightest lit body in view), and the light block the rings and the atmosphere are lit by."""
from __future__ import annotations

import math
import struct

from ..core import photometry
from ..scene import materials
from . import frame_state

_LIGHT = struct.Struct("=24f")


def physical(scene):
    """The physical photometry draws the solar_system preset (the 2016 scenes have no true distances)."""
    g = scene.gl_universe
    return g.photometry == "physical" and g.preset == "solar_system"


def exposure(scene, candidates):
    """The exposure in stops: scene.gl_universe.exposure, or with auto_exposure the one core.photometry.
    auto_exposure() meters on `candidates` [(Law, phase angle, irradiance)] (the lit bodies in view)."""
    g = scene.gl_universe
    if not g.auto_exposure:
        return photometry.check_exposure(g.exposure)
    return photometry.auto_exposure([photometry.metered(law, alpha, light) for law, alpha, light in candidates],
                                    default=photometry.check_exposure(g.exposure))


def irradiance(scene, frame, name):
    return photometry.irradiance(frame_state.heliocentric(scene, frame).helio[name])


def phase_angle(sun_view, centre_view):
    """The phase angle of a body drawn at `centre_view` with the Sun at `sun_view` (view space, the eye at 0)."""
    s = [a - b for a, b in zip(sun_view, centre_view)]
    e = [-b for b in centre_view]
    return photometry.phase_angle(s, e)


def block(ob, light_scale):
    """GluPhotometry bytes of a lit body (its law and map mean), lit by `light_scale`."""
    body_law = photometry.law(ob.gl_universe.body)
    return photometry.pack(body_law, photometry.albedo_scale(body_law, materials.map_mean(ob)), light_scale)


def scaled_light(light_bytes, factor):
    """The light block with its colour (Lc) times `factor`: the rings and the atmosphere in I/F, lit as
    their body is."""
    if factor == 1.0:
        return light_bytes
    v = list(_LIGHT.unpack(light_bytes))
    v[8:11] = (v[8] * factor, v[9] * factor, v[10] * factor)
    if not all(map(math.isfinite, v[8:11])):
        raise ValueError(f"light scale: must be finite, got {factor!r}")
    return _LIGHT.pack(*v)
