"""One panoramic Blender camera, the same picture in GL_UNIVERSE and in Cycles: the lit pixels overlap
(IoU >= 0.9), for each panorama type GL_UNIVERSE draws, in square and oblong frames (a fisheye then
stretches over the frame as Cycles stretches it; the equisolid sensor fits the frame as Cycles fits it)."""
import math

import pytest

from support.engine_frames import LUMA, blender_frame

pytestmark = pytest.mark.gpu
LIT = 0.3           # linear luminance: the Sun and the day sides; the night sides' ambient is below 0.15


def _scene(projection, w, h):
    """heliocentric, flat textures, 3 Earth radii from the Earth on its evening side: the Earth's crescent,
    the Moon, the Sun and Venus in one frame; only what both engines draw (no glare, atmosphere or overlays)."""
    from mathutils import Vector
    from gluniverse_addon.scene import body_objects, build_scene, camera
    scene = build_scene("heliocentric", textures=False)
    scene.frame_set(30)
    g = scene.gl_universe
    g.show_orbits = g.show_labels = g.show_markers = g.sun_glare = g.show_atmosphere = False
    dg = scene.view_layers[0].depsgraph
    earth = body_objects(scene)["Earth"]
    centre = earth.evaluated_get(dg).matrix_world.translation.copy()
    offset = Vector((2.0, -2.0, 0.6)).normalized() * 3 * earth.gl_universe.radii[0]
    scene.camera.parent = None
    scene.camera.location = centre + offset
    scene.camera.rotation_euler = (-offset).to_track_quat("-Z", "Y").to_euler()
    if projection == "mirrorball":                  # a Camera field only (render.py has no flag for it)
        camera.set_projection(scene.camera, "fisheye")
        scene.camera.data.panorama_type = "MIRRORBALL"
    else:
        camera.set_projection(scene.camera, projection.split()[0], fov=180.0, resolution=(w, h))
    if projection == "equirect part":
        cam = scene.camera.data
        cam.latitude_min, cam.latitude_max = math.radians(-30.0), math.radians(60.0)
        cam.longitude_min, cam.longitude_max = math.radians(-100.0), math.radians(120.0)
    dg.update()
    return scene


@pytest.mark.parametrize("projection, size", [("fisheye", (160, 160)), ("equisolid", (160, 160)),
                                              ("equirect", (256, 128)), ("mirrorball", (160, 160)),
                                              ("fisheye", (224, 128)), ("equisolid", (128, 224)),
                                              ("equirect part", (192, 96))])
def test_gl_and_cycles_light_the_same_pixels(gpu_ready, projection, size):
    from gluniverse_addon.draw import engine
    w, h = size
    scene = _scene(projection, w, h)
    # Both antialiased over the pixel (Cycles: a 1 px box filter), Cycles with samples enough that its noise
    # on the night sides stays under the threshold.
    gl = engine.render_pixels(scene, scene.view_layers[0].depsgraph, w, h, samples=16)[..., :3] @ LUMA > LIT
    cycles = blender_frame(scene, "CYCLES", w, h, 64) @ LUMA > LIT
    assert gl.sum() > 300, gl.sum()
    iou = (gl & cycles).sum() / (gl | cycles).sum()
    print(f"{projection}: IoU {iou:.3f} over {gl.sum()} lit GL pixels")
    assert iou >= 0.9, iou
