"""EEVEE and Cycles under the physical photometry (the solar_system preset's default) against the GL frame:
the same law in the node materials (scene/materials.py _photometry_factor: EEVEE's emission from the lamp's
irradiance, Cycles' Lambert BSDF with mu0 taken out) and the Earth's atmosphere (scene/atmosphere_shell.py in
Blender, the GL shell in the GL frame), lit masks IoU >= 0.9 and mean brightness within 1.25x, 160 x 90 px."""
import pytest

from support.engine_frames import blender_frame, compare, eevee_engine, gl_frames
from test_engines import IOU_MIN, _aim, _build

BRIGHTNESS_FACTOR = 1.25

# (body aimed at, turn from the sunward direction, exposure): the outer planets brought up to the range
# The first frame is 2024-04-08, the total eclipse: the GL frame draws the Moon's penumbra on the Earth from the true
# geometry, EEVEE and Cycles at compressed scale none (docs/engines.md), so the Earth is seen a week later.
EARTH_FRAME = 8
AIMS = [("Mercury", 30.0, -2.0), ("Venus", 60.0, -2.0), ("Earth", 50.0, -2.0), ("Moon", 300.0, -2.0), ("Mars", 30.0, -2.0),
        ("Jupiter", 30.0, 1.0), ("Saturn", 30.0, 4.0), ("Uranus", 30.0, 6.0), ("Neptune", 30.0, 7.0)]


@pytest.mark.slow
@pytest.mark.bpy
@pytest.mark.gpu
@pytest.mark.parametrize("engine", ["EEVEE", "CYCLES"])
@pytest.mark.parametrize("body,turn,exposure", AIMS, ids=[a[0] for a in AIMS])
def test_engines_carry_the_physical_photometry(gpu_ready, body, turn, exposure, engine):
    scene = _build("solar_system")
    assert scene.gl_universe.photometry == "physical"
    scene.gl_universe.exposure = exposure
    scene.frame_set(EARTH_FRAME if body == "Earth" else 1)
    _aim(scene, body, turn)
    assert scene.gl_universe.show_atmosphere
    gl, ambient = gl_frames(scene, 160, 90)
    engine_id = eevee_engine() if engine == "EEVEE" else "CYCLES"
    other = blender_frame(scene, engine_id, 160, 90, samples=4 if engine == "EEVEE" else 16)
    result = compare(gl, ambient, other, scene, [body])
    print(body, engine, result)
    iou, ratio, pixels = result[body]
    assert pixels >= 300 and iou >= IOU_MIN, result
    assert 1 / BRIGHTNESS_FACTOR <= ratio <= BRIGHTNESS_FACTOR, result
