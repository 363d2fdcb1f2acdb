"""Labels and markers of a panoramic frame are drawn in the frame itself (draw.panorama_overlays): the
same size at the image's centre and beside a cube face's edge, and whole where a label crosses it."""
import math

import numpy as np
import pytest

W = H = 512
FACE_EDGE_PX = W / 2 + W / 2 * 45 / 90      # the front face's right edge (45 degrees) in a 180 degree fisheye


@pytest.mark.parametrize("kind", ["FISHEYE_EQUIDISTANT", "FISHEYE_EQUISOLID", "EQUIRECTANGULAR", "MIRRORBALL"])
def test_image_coords_inverts_directions(kind):
    from gluniverse_addon.core import panorama as core
    lens = core.Lens(kind, fov=math.radians(220) if kind == "FISHEYE_EQUIDISTANT" else math.pi)
    u, v = np.meshgrid(np.linspace(0.01, 0.99, 41), np.linspace(0.01, 0.99, 41))
    d, valid = core.directions(lens, u, v)
    back_u, back_v, shown = core.image_coords(lens, d)
    assert shown[valid].all()
    assert np.abs(back_u - u)[valid].max() < 1e-12 and np.abs(back_v - v)[valid].max() < 1e-12


@pytest.fixture
def earth_alone(gpu_ready):
    """A heliocentric scene showing only the Earth (its disc under a pixel), and a fisheye's frame of it
    with the Earth `angle` degrees right of the view axis: frame(angle, labels, markers)."""
    from gluniverse_addon.core import panorama as core
    from gluniverse_addon.draw import antialias, panorama
    from gluniverse_addon.scene import body_objects, build_scene
    scene = build_scene("heliocentric")
    objs = body_objects(scene)
    for name, ob in objs.items():
        ob.hide_render = name not in ("Earth", "Stars")
    dg = scene.view_layers[0].depsgraph
    dg.update()
    earth = np.array(objs["Earth"].evaluated_get(dg).matrix_world.translation)
    radius = objs["Earth"].gl_universe.radius
    lens = core.Lens("FISHEYE_EQUIDISTANT", fov=math.pi)
    g = scene.gl_universe

    def frame(angle, labels, markers):
        a = math.radians(angle)
        cam = np.eye(4)
        cam[:3, 3] = earth - 400 * radius * np.array([math.sin(a), 0.0, -math.cos(a)])
        g.show_labels, g.show_markers, g.show_orbits = labels, markers, False
        return panorama.render(scene, dg, np.linalg.inv(cam), lens, W, H, frame=1,
                               offsets=antialias.offsets_px(1), clip=(0.01 * radius, 1e6))[..., :3]
    return frame


def _box(on, off):
    rows, cols = np.nonzero(np.abs(on - off).max(axis=-1) > 0.05)
    assert len(rows), "nothing drawn"
    return rows.min(), rows.max() + 1, cols.min(), cols.max() + 1, len(rows)


@pytest.mark.gpu
def test_a_label_is_the_same_size_at_the_centre_and_across_a_face_edge(earth_alone):
    bare = {a: earth_alone(a, False, False) for a in (0, 40, 80)}
    boxes = {a: _box(earth_alone(a, True, False), bare[a]) for a in bare}
    y0, y1, x0, x1, _ = boxes[0]
    for angle, (b0, b1, c0, c1, _) in boxes.items():
        assert abs((b1 - b0) - (y1 - y0)) <= 0.1 * (y1 - y0), (angle, boxes)       # height within 10 %
        assert abs((c1 - c0) - (x1 - x0)) <= 0.1 * (x1 - x0), (angle, boxes)       # width: drawn whole
    c0, c1 = boxes[40][2:4]
    assert c0 < FACE_EDGE_PX < c1, boxes[40]                      # that label straddles the face's edge


@pytest.mark.gpu
def test_a_marker_is_the_same_size_at_the_centre_and_beside_a_face_edge(earth_alone):
    pixels = {a: _box(earth_alone(a, False, True), earth_alone(a, False, False))[4] for a in (0, 44, 80)}
    assert max(pixels.values()) <= 1.25 * min(pixels.values()), pixels
