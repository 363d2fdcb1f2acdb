"""The real GLSL (shaders/shadows.glsl) against the float64 reference and mpmath, on the GPU.

Inputs are rounded to float32 first and the reference gets exactly those values, so the
tolerance covers only the shader's arithmetic (docs/lighting.md, "Eclipses"):
    tol = 2e-6 + (2 h dd + 2 pi r dr + 2 pi R dR) / (pi R^2) + 2 c dR / R,
    dd = 16 eps (rad), dR = 8 eps R, dr = 8 eps r, eps = 2^-24,
from |dA/dd| = 2h, |dA/dr| <= 2 pi r, |dA/dR| <= 2 pi R (c: covered part, h: half chord);
2e-6 bounds the A ~ gap^1.5 term at the contacts, where dA/dd -> 0.
"""
import mpmath
import numpy as np
import pytest

from glsl_reference import shadows as ref
from gluniverse_addon.core import shadows as core

pytestmark = pytest.mark.gpu
EPS = 2.0 ** -24
SUN_KM, AU = 695_700.0, 1.495978707e8


def f32(a):
    return np.asarray(a, dtype=np.float32).astype(np.float64)


def half_chord(R, r, d):
    k = (R + r - d) * (d + R - r) * (d - R + r) * (d + R + r)
    part = (d > np.abs(R - r)) & (d < R + r)
    return np.where(part, np.sqrt(np.maximum(k, 0)) / (2 * np.where(d > 0, d, 1)), 0.0)


def tolerance(R, r, d, c):
    dd, dR, dr = 16 * EPS, 8 * EPS * R, 8 * EPS * r
    return 2e-6 + (2 * half_chord(R, r, d) * dd + 2 * np.pi * r * dr + 2 * np.pi * R * dR) / (np.pi * R * R) \
        + 2 * c * dR / R


def random_geometry(n, seed):
    """Points within 7000 km of the origin, the Sun 0.4-30 AU away, an occluder 1e4-1e6 km away
    near the Sun's direction with an angular size 0.2-6 times the Sun's."""
    rng = np.random.default_rng(seed)
    p = rng.uniform(-7000, 7000, (n, 3))
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    ds = AU * np.exp(rng.uniform(np.log(0.4), np.log(30), n))
    R = np.arcsin(SUN_KM / ds)
    do = np.exp(rng.uniform(np.log(1e4), np.log(1e6), n))
    r = R * np.exp(rng.uniform(np.log(0.2), np.log(6), n))
    occ_r = do * np.sin(r)
    off = rng.normal(size=(n, 3))
    off -= (off * u).sum(1, keepdims=True) * u
    off /= np.linalg.norm(off, axis=1, keepdims=True)
    sep = (R + r) * rng.uniform(0, 1.1, n)
    v = u * np.cos(sep)[:, None] + off * np.sin(sep)[:, None]
    sun = p + u * ds[:, None]
    occ = p + v * do[:, None]
    return f32(p), f32(sun), f32(np.full(n, SUN_KM)), f32(occ), f32(occ_r)


def angles(to_sun, sun_r, to_occ, occ_r):
    R = np.arcsin(sun_r / np.linalg.norm(to_sun, axis=1))
    r = np.arcsin(occ_r / np.linalg.norm(to_occ, axis=1))
    return R, r, ref.angle_between(to_sun, to_occ)


def test_random_geometry_agrees_with_the_reference(gpu_ready):
    from glsl_reference.gpu import shadows as gpu_shadows
    p, sun, sun_r, occ, occ_r = random_geometry(200_000, seed=1)
    to_sun, to_occ = f32(sun - p), f32(occ - p)      # the shader gets these float32 differences
    gpu = gpu_shadows.covered_by(to_sun, sun_r, to_occ, occ_r)
    want = ref.hidden_by(to_sun, sun_r, to_occ, occ_r)
    R, r, d = angles(to_sun, sun_r, to_occ, occ_r)
    ratio = np.abs(gpu - want) / tolerance(R, r, d, want)
    assert np.all(np.isfinite(gpu))
    assert ratio.max() <= 1.0, f"worst error/tolerance {ratio.max():.3f}, max abs {np.abs(gpu - want).max():.2e}"
    assert 0.2 < np.mean((want > 0) & (want < 1)) < 0.8        # the cases are mostly partial


def mp_covered(R, r, d):
    R, r, d = (mpmath.mpf(float(x)) for x in (R, r, d))
    if d >= R + r:
        return 0.0
    if d <= abs(R - r):
        return float(min(R, r) ** 2 / R ** 2)
    a = mpmath.acos((d * d + R * R - r * r) / (2 * d * R))
    b = mpmath.acos((d * d + r * r - R * R) / (2 * d * r))
    return float((R * R * (a - mpmath.sin(2 * a) / 2) + r * r * (b - mpmath.sin(2 * b) / 2)) / (mpmath.pi * R * R))


S = 4.65e-3
HARD = {
    "no overlap": (S, 0.9 * S, 2.5 * S), "first contact": (S, 1.05 * S, 2.05 * S),
    "gap 1e-7 inside first contact": (S, 1.05 * S, 2.05 * S - 1e-7),
    "internal tangency (total)": (S, 1.05 * S, 0.05 * S), "annular": (S, 0.95 * S, 0.02 * S),
    "total": (S, 1.06 * S, 0.03 * S), "centres coincident": (S, S, 0.0), "coincident annular": (S, 0.5 * S, 0.0),
    "transit": (S, 1.6e-5, 0.3 * S), "separation 1e-4": (S, S, 1e-4), "separation 1e-3": (S, S, 1e-3),
    "Earth from the Moon": (S, 2.6e-2, 2.8e-2), "point light hidden": (0.0, S, 0.5 * S),
    "point light free": (0.0, S, 1.5 * S), "Sun from Neptune": (3.1e-5, 2.9e-5, 3.0e-5),
}


@pytest.mark.parametrize("case", sorted(HARD))
def test_disc_overlap_hard_cases(gpu_ready, case):
    from glsl_reference.gpu import shadows as gpu_shadows
    R, r, d = (float(np.float32(x)) for x in HARD[case])
    got = float(gpu_shadows.disc_covered(R, r, d)[0])
    want = mp_covered(R, r, d) if R > 0 else float(d < r)
    tol = tolerance(np.array(R), np.array(r), np.array(d), want) if R > 0 else 0.0
    assert np.isfinite(got) and abs(got - want) <= tol, (got, want, tol)


@pytest.mark.parametrize("case, to_sun, to_occ, occ_r, want", [
    ("point inside the occluder", (1e3, 0, 0), (0.5, 0, 0), 1.0, 1.0),
    ("point inside the Sun", (1.0, 0, 0), (5.0, 0, 0), 1.0, 0.0),
    ("occluder beyond the Sun", (1e3, 0, 0), (2e3, 0, 0), 500.0, 0.0),
    ("occluder at the light", (1e3, 0, 0), (1e3, 0, 0), 20.0, 1.0),
    ("unused slot", (1e3, 0, 0), (500.0, 0, 0), 0.0, 0.0),
    ("occluder behind the point", (1e3, 0, 0), (-50.0, 0, 0), 10.0, 0.0),
    ("acos would round this to 0: 1e-4 rad", (1.5e8, 0, 0), (3.8e5, 38.0, 0), 1737.4, None)])
def test_conventions(gpu_ready, case, to_sun, to_occ, occ_r, want):
    from glsl_reference.gpu import shadows as gpu_shadows
    got = float(gpu_shadows.covered_by([to_sun], 10.0 if want is not None else SUN_KM, [to_occ], occ_r)[0])
    if want is None:
        want = float(ref.hidden_by(np.array(to_sun), SUN_KM, np.array(to_occ), occ_r))
        R, r, d = angles(np.array([to_sun], float), np.array([SUN_KM]), np.array([to_occ], float), np.array([occ_r]))
        assert abs(got - want) <= tolerance(R, r, d, want)[0]
    else:
        assert got == want


JD_2024 = 2460409.262835
NASA_2024 = (25 + 17.2 / 60, -(104 + 8.3 / 60))


def test_glu_sunlight_places_the_2024_umbra_like_core(gpu_ready):
    """glu_sunlight() with core's block on the Earth's surface at greatest eclipse, against the
    float64 reference on the same (float32) block and against core.sunlight()."""
    from glsl_reference.gpu import shadows as gpu_shadows
    block = core.shadow_block("Earth", JD_2024, model="de421")
    lat, lon = np.meshgrid(np.linspace(NASA_2024[0] - 1.6, NASA_2024[0] + 1.6, 161),
                           np.linspace(NASA_2024[1] - 1.8, NASA_2024[1] + 1.8, 181))
    p = core.surface_points("Earth", lat, lon).reshape(-1, 3)
    gpu = gpu_shadows.sunlight(p, block)
    b = block.astype(np.float64)
    pf = f32(p)
    want = ref.sunlight(pf, b[0, :3], b[0, 3], b[1:5, :3], b[1:5, 3])
    R, r, d = angles(b[0, :3] - pf, np.full(len(pf), b[0, 3]), b[1, :3] - pf, np.full(len(pf), b[1, 3]))
    assert np.all(np.abs(gpu - want) <= tolerance(R, r, d, 1 - want))
    sun = core.sunlight("Earth", lat, lon, JD_2024, model="de421", occluders=("Moon",)).reshape(-1)
    assert np.abs(gpu - sun).max() < 0.01
    centre_gpu, centre_core = p[gpu == 0].mean(axis=0), p[sun == 0].mean(axis=0)
    assert np.linalg.norm(centre_gpu - centre_core) < 1.0                 # km
    assert (gpu == 0).sum() == pytest.approx((sun == 0).sum(), rel=0.02)


def test_empty_block_is_full_sunlight(gpu_ready):
    from glsl_reference.gpu import shadows as gpu_shadows
    assert np.all(gpu_shadows.sunlight(np.zeros((4, 3)), np.zeros((6, 4))) == 1.0)
    with pytest.raises(ValueError, match="^block"):
        gpu_shadows.sunlight(np.zeros((4, 3)), np.zeros((5, 4)))
