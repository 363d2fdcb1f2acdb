"""The draw routine's matrix backends (pyglm and the NumPy fallback for plain Blender) agree."""
import numpy as np
import pytest

from gluniverse_addon.draw import matrices


def random_affine(rng):
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    m = np.eye(4)
    m[:3, :3] = q @ np.diag(rng.uniform(0.1, 10, 3))
    m[:3, 3] = rng.normal(size=3) * 1e8          # solar-system translations: float64 matters
    return m


@pytest.mark.skipif(matrices.glm is None, reason="pyglm is pinned in requirements.txt")
def test_backends_agree():
    rng = np.random.default_rng(3)
    g, n = matrices._Glm, matrices._Numpy
    for _ in range(200):
        a, b = random_affine(rng), random_affine(rng)
        p = rng.normal(size=3) * 1e8
        for op in ("col_major", "normal_block"):
            ga = np.frombuffer(getattr(g, op)(g.mul(g.from_rows(a), g.from_rows(b))), np.float32)
            na = np.frombuffer(getattr(n, op)(n.mul(n.from_rows(a), n.from_rows(b))), np.float32)
            np.testing.assert_allclose(ga, na, rtol=1e-6, atol=1e-6 * np.abs(na).max())
        ab_g, ab_n = g.mul(g.from_rows(a), g.from_rows(b)), n.mul(n.from_rows(a), n.from_rows(b))
        np.testing.assert_allclose(g.point(ab_g), n.point(ab_n), rtol=1e-13, atol=1e-13 * np.abs(ab_n).max())
        np.testing.assert_array_equal(n.point(ab_n), (a @ b)[:3, 3])
        for i in range(3):
            np.testing.assert_allclose(g.column(ab_g, i), n.column(ab_n, i), rtol=1e-13, atol=1e-13 * np.abs(ab_n).max())
            np.testing.assert_array_equal(n.column(ab_n, i), (a @ b)[:3, i])
        assert g.point(g.with_translation(g.from_rows(a), p)) == tuple(p.tolist())
        np.testing.assert_allclose(np.frombuffer(g.col_major(g.scaled(g.from_rows(a), 0.5)), np.float32),
                                   np.frombuffer(n.col_major(n.scaled(a, 0.5)), np.float32), rtol=1e-6)
    # GLSL reads column-major: element (row 0, col 3) is the x translation, the 13th float.
    assert np.frombuffer(g.col_major(g.from_rows(a)), np.float32)[12] == np.float32(a[0, 3])


@pytest.mark.gpu
def test_frames_are_the_same_with_the_numpy_fallback(gpu_ready, monkeypatch):
    from gluniverse_addon.draw import engine, frame_state, scene_draw, terms
    from gluniverse_addon.scene import build_scene
    scene = build_scene("solar_system", scale="true", focus="Earth", textures=False, frame_end=5)
    dg = scene.view_layers[0].depsgraph
    fast = engine.render_pixels(scene, dg, 160, 90)
    monkeypatch.setattr(scene_draw, "M", matrices._Numpy)
    monkeypatch.setattr(frame_state, "M", matrices._Numpy)
    monkeypatch.setattr(terms, "M", matrices._Numpy)
    slow = engine.render_pixels(scene, dg, 160, 90)
    assert fast[..., :3].max() > 0.05                   # a lit frame (physical photometry, default exposure)
    np.testing.assert_allclose(fast, slow, atol=2e-6)
