"""The real GLSL (shaders/lighting.glsl) against the float64 reference, on the GPU."""
import numpy as np
import pytest

from glsl_reference import colour
from glsl_reference import lighting as ref
from glsl_reference.lighting_cases import (GLOBAL_AMBIENT, border_allowance, light, material, random_samples,
                            tolerance)

pytestmark = pytest.mark.gpu
AU_KM = 149_597_870.7


def both(P, N, T, **kw):
    from glsl_reference.gpu import lighting as gpu_lighting
    g = gpu_lighting.shade(P, N, T, **kw)
    r = ref.shade(P, N, T, **kw)
    _, _, s = ref.terms(P, N, T, **kw)
    return g, r, s


def error_ratio(P, N, T, **kw):
    """Worst |gpu - ref| / tolerance over samples away from the N.L = 0 and x = 0 borders."""
    g, r, s = both(P, N, T, **kw)
    assert np.all(np.isfinite(g))
    tol = tolerance(r, s, kw["material"]["shininess"])
    extra, near = border_allowance(P, N, T, kw["eye"], kw["light"], kw["material"], kw["model"])
    assert np.all(np.abs(g - r) <= tol + extra), "a border sample is outside both branches"
    return float(np.max(np.abs(g - r)[~near] / tol[~near]))


@pytest.mark.parametrize("model", ["blinn", "phong"])
@pytest.mark.parametrize("scale", [1.0, 1e3])
@pytest.mark.parametrize("shininess", [1.0, 50.0, 512.0])
def test_random_samples_agree(gpu_ready, model, scale, shininess):
    P, N, T = random_samples(100_000, scale, seed=int(scale) + int(shininess))
    lgt = light(np.array([3.0, 2.0, 1.0]) * 2 * scale, kl=0.05 / scale, kq=0.01 / scale**2)
    ratio = error_ratio(P, N, T, eye=np.array([0.5, -0.5, 4.0]) * scale, light=lgt,
                        material=material(shininess), global_ambient=GLOBAL_AMBIENT, model=model)
    assert ratio <= 1.0, f"worst error/tolerance {ratio:.3f}"


@pytest.mark.parametrize("model", ["blinn", "phong"])
def test_directional_light_agrees(gpu_ready, model):
    P, N, T = random_samples(20_000, 1.0, seed=7)
    lgt = light((1.0, -2.0, 0.5), directional=True)
    ratio = error_ratio(P, N, T, eye=[0, 0, 4], light=lgt, material=material(30.0),
                        global_ambient=GLOBAL_AMBIENT, model=model)
    assert ratio <= 1.0


def _one(P, N, *, eye, lgt, mat, model):
    P, N = np.atleast_2d(P).astype(float), np.atleast_2d(N).astype(float)
    T = np.full_like(P, 0.8)
    kw = dict(eye=eye, light=lgt, material=mat, global_ambient=GLOBAL_AMBIENT, model=model)
    g, r, s = both(P, N, T, **kw)
    return g, r, tolerance(r, s, mat["shininess"])


HARD_CASES = {
    # name: (P, N, eye, light kwargs, shininess, expectation on the reference)
    "viewer opposite the light": ((0, 0, 0), (0, 0, 1), (0, 0, -1), dict(position=(0, 0, 1)), 50.0, "no-spec"),
    "zero normal": ((0, 0, 0), (0, 0, 0), (0, 0, 2), dict(position=(0, 0, 3)), 50.0, "ambient-only"),
    "tiny normal": ((0, 0, 0), (1e-11, 0, 0), (0, 0, 2), dict(position=(0, 0, 3)), 50.0, "ambient-only"),
    "light at the point": ((1, 2, 3), (0, 0, 1), (1, 2, 6), dict(position=(1, 2, 3), kc=2.0), 50.0, "ambient-only"),
    "shininess 0": ((0, 0, 0), (0, 0.6, 0.8), (0, 0, 3), dict(position=(0, 1, 3)), 0.0, "spec-one"),
    "shininess 4096": ((0, 0, 0), (0, 0, 1), (0.01, 0, 3), dict(position=(0, 0, 3)), 4096.0, "finite"),
    "grazing N.L = 0": ((0, 0, 0), (0, 0, 1), (0, 1, 1), dict(position=(5, 0, 0)), 50.0, "no-spec"),
    "light behind the surface": ((0, 0, 0), (0, 0, 1), (0, 0, 3), dict(position=(1, 0, -3)), 5.0, "no-spec"),
}


@pytest.mark.parametrize("model", ["blinn", "phong"])
@pytest.mark.parametrize("case", sorted(HARD_CASES))
def test_hard_cases(gpu_ready, case, model):
    P, N, eye, lkw, alpha, expect = HARD_CASES[case]
    g, r, tol = _one(P, N, eye=eye, lgt=light(**lkw), mat=material(alpha), model=model)
    assert np.all(np.isfinite(g)) and np.all(np.isfinite(r))
    assert np.all(np.abs(g - r) <= tol), (g, r)
    _, _, s = ref.terms(np.atleast_2d(P), np.atleast_2d(N).astype(float), np.full((1, 3), 0.8),
                        eye=eye, light=light(**lkw), material=material(alpha),
                        global_ambient=GLOBAL_AMBIENT, model=model)
    _, d, _ = ref.terms(np.atleast_2d(P), np.atleast_2d(N).astype(float), np.full((1, 3), 0.8),
                        eye=eye, light=light(**lkw), material=material(alpha),
                        global_ambient=GLOBAL_AMBIENT, model=model)
    if expect == "no-spec" and not (case == "viewer opposite the light" and model == "phong"):
        assert np.all(s == 0)
    if expect == "ambient-only":
        assert np.all(s == 0) and np.all(d == 0)
    if expect == "spec-one":
        np.testing.assert_allclose(s / (np.asarray(material(0)["specular"]) * light()["color"]),
                                   1.0 / (1 + 0.05 * np.sqrt(10) + 0.01 * 10), rtol=1e-12)  # d = |(0,1,3)|


@pytest.mark.parametrize("model", ["blinn", "phong"])
def test_thirty_au_shades_like_the_origin(gpu_ready, model):
    """A patch at 30 AU seen from 5000 km shades like the same patch moved to the origin."""
    rng = np.random.default_rng(11)
    local = rng.uniform(-2000, 2000, size=(5000, 3))            # km, a planet-sized patch
    N = rng.normal(size=(5000, 3))
    T = rng.random((5000, 3))
    far = np.array([30 * AU_KM, 0.3 * AU_KM, -0.01 * AU_KM])
    eye_local = np.array([0.0, 0.0, 5000.0])
    lgt_far = light(position=(0, 0, 0), kc=1.0, kl=0.0, kq=0.0)
    lgt_local = light(position=tuple(-far), kc=1.0, kl=0.0, kq=0.0)
    kw = dict(material=material(50.0), global_ambient=GLOBAL_AMBIENT, model=model)
    from glsl_reference.gpu import lighting as gpu_lighting
    g_far = gpu_lighting.shade(local + far, N, T, eye=eye_local + far, light=lgt_far, **kw)
    g_near = gpu_lighting.shade(local, N, T, eye=eye_local, light=lgt_local, **kw)
    r = ref.shade(local, N, T, eye=eye_local, light=lgt_local, **kw)
    _, _, s = ref.terms(local, N, T, eye=eye_local, light=lgt_local, **kw)
    tol = tolerance(r, s, 50.0)
    extra, _ = border_allowance(local, N, T, eye_local, lgt_local, kw["material"], model)
    assert np.all(np.abs(g_far - r) <= tol + extra)
    assert np.all(np.abs(g_near - r) <= tol + extra)


def test_srgb_8bit_images_match(gpu_ready):
    """A lit sphere image: after 8-bit sRGB encoding at most 0.1 % of pixels differ, by 1 level."""
    size = 256
    v, u = np.mgrid[0:size, 0:size]
    x = (u + 0.5) / size * 2 - 1
    y = (v + 0.5) / size * 2 - 1
    inside = x * x + y * y < 1
    z = np.sqrt(np.clip(1 - x * x - y * y, 0, None))
    P = np.stack([x, y, z], axis=-1)[inside]
    N = P.copy()
    T = np.stack([0.5 + 0.5 * x, 0.4 + 0 * x, 0.5 - 0.5 * y], axis=-1)[inside]
    for model in ("blinn", "phong"):
        kw = dict(eye=[0, 0, 6], light=light((4, 3, 5)), material=material(40.0),
                  global_ambient=GLOBAL_AMBIENT, model=model)
        from glsl_reference.gpu import lighting as gpu_lighting
        g = colour.to_8bit(gpu_lighting.shade(P, N, T, **kw)).astype(int)
        r = colour.to_8bit(ref.shade(P, N, T, **kw)).astype(int)
        diff = np.abs(g - r).max(axis=1)
        assert diff.max() <= 1
        assert np.count_nonzero(diff) <= 0.001 * len(diff)


def test_gpu_path_refuses_bad_input(gpu_ready):
    from glsl_reference.gpu import lighting as gpu_lighting
    with pytest.raises(ValueError, match="material.shininess"):
        gpu_lighting.shade([[0, 0, 0]], [[0, 0, 1]], [[1, 1, 1]], eye=[0, 0, 1], light=light(),
                       material=material(-1.0), global_ambient=GLOBAL_AMBIENT)
    with pytest.raises(ValueError, match="T"):
        gpu_lighting.shade([[0, 0, 0]], [[0, 0, 1]], [[1, 1]], eye=[0, 0, 1], light=light(),
                       material=material(), global_ambient=GLOBAL_AMBIENT)
