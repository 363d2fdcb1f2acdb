"""The single-scattering atmosphere: constants, the optical-depth table, the cheap march
against a fine quadrature, and what it looks like (blue day limb, red terminator, dark night)."""
from functools import cache

import numpy as np
import pytest

from glsl_reference import atmosphere as ref
from gluniverse_addon.core import atmosphere

ATM = atmosphere.EARTH
R = ATM["radius"]
SUN = np.array([1.0, 0.0, 0.0])


@cache
def earth_lut():
    """The Earth's optical-depth table, made once for the tests that read it (read-only)."""
    lut = atmosphere.transmittance_lut(ATM)
    lut.flags.writeable = False
    return lut


def limb_rays(heights_km, angles_deg, distance=4.0):
    """Rays along +y grazing the limb at tangent height h, at angle a from the Sun in the x-z plane."""
    h, a = np.meshgrid(np.asarray(heights_km, float), np.radians(angles_deg))
    h, a = h.ravel(), a.ravel()
    q = np.stack([np.cos(a), np.zeros_like(a), np.sin(a)], axis=1)
    o = (R + h)[:, None] * q - np.array([0.0, distance * R, 0.0])
    return o, np.tile([0.0, 1.0, 0.0], (h.size, 1))


def test_constants_are_the_cited_ones():
    assert ATM["rayleigh"] == (5.802e-3, 13.558e-3, 33.1e-3)             # Bruneton 2017, 1/km
    assert (ATM["rayleigh_height"], ATM["mie_height"]) == (8.0, 1.2)      # issue 17, Bruneton 2017
    assert ATM["mie_scattering"] / ATM["mie_extinction"] == pytest.approx(0.9, abs=1e-3)
    # Rayleigh's 1/lambda^4 law between the three wavelengths (680, 550, 440 nm) within 3 %
    lam = np.array([680.0, 550.0, 440.0])
    assert np.allclose(np.array(ATM["rayleigh"]) / ATM["rayleigh"][0], (lam[0] / lam) ** 4, rtol=0.03)


def test_column_quadrature_against_closed_forms():
    """The table builder's columns: a vertical ray has H (1 - exp(-70/H)); a horizontal and a
    descending grazing ray match a 2-million-point trapezoid."""
    top = ATM["top"]
    col = atmosphere.columns(np.array([R]), np.array([1.0]), np.array([top - R]), R, (8.0, 1.2))[0]
    assert np.allclose(col, [8 * -np.expm1(-70 / 8), 1.2 * -np.expm1(-70 / 1.2)], rtol=1e-12)
    for h, mu in ((10.0, 0.0), (10.0, -0.05), (0.5, 0.02)):
        r0 = R + h
        d = -r0 * mu + np.sqrt(r0 ** 2 * (mu ** 2 - 1) + top ** 2)
        s = np.linspace(0, d, 2_000_001)
        alt = np.sqrt(r0 ** 2 + s * s + 2 * r0 * mu * s) - R
        brute = [np.trapz(np.exp(-alt / H), s) for H in (8.0, 1.2)]
        assert np.allclose(atmosphere.columns(np.array([r0]), np.array([mu]), np.array([d]), R, (8.0, 1.2))[0],
                           brute, rtol=1e-6)


@pytest.mark.parametrize("band, bound", [((0, 80), 5e-4), ((80, 90), 5e-4), ((90, 98), 1e-3)])
def test_table_against_exact_columns(band, bound):
    """Transmittance toward the Sun, exp(-beta column), with the column read from the 256 x 64 table
    (bilinear) against the reference's own quadrature, for the blue Rayleigh (0.0331/km) and the Mie
    (0.00444/km) extinction, from 0-69 km.  Measured worst: 3.4e-5 (zenith 0-80), 9.0e-5 (80-90), 1.2e-4 (90-98)."""
    lut = earth_lut()
    rng = np.random.default_rng(4)
    worst = 0.0
    for _ in range(300):
        h, z = rng.uniform(0, 69), np.radians(rng.uniform(*band))
        if (R + h) * np.sin(z) < R and z > np.pi / 2:
            continue                                          # the planet hides the Sun
        x, sun = np.array([[R + h, 0.0, 0.0]]), np.array([np.cos(z), np.sin(z), 0.0])
        col = ref.lut_columns(lut, np.array([R + h]), np.array([np.cos(z)]), ATM)[0]
        exact_r = ref._exact_column(x, sun, dict(ATM, rayleigh=(1.0, 0, 0), mie_extinction=0.0))[0, 0]
        exact_m = ref._exact_column(x, sun, dict(ATM, rayleigh=(0.0, 0, 0), mie_extinction=1.0))[0, 0]
        worst = max(worst, abs(np.exp(-0.0331 * col[0]) - np.exp(-0.0331 * exact_r)),
                    abs(np.exp(-ATM["mie_extinction"] * col[1]) - np.exp(-ATM["mie_extinction"] * exact_m)))
    print(f"worst transmittance difference {worst:.2e}")
    assert worst < bound, worst


def test_fine_quadrature_has_converged():
    o, d = limb_rays([0.5, 10.0, 30.0], [0.0, 85.0])
    coarse = ref.exact(o, d, SUN, ATM, steps=2000)
    fine = ref.exact(o, d, SUN, ATM, steps=4000)
    assert np.max(np.abs(coarse - fine)) < 1e-7 * np.max(fine)


def test_march_against_fine_quadrature():
    """The shader's scheme against the fine quadrature, as a fraction of the brightest value:
    measured 0.234 (4 samples), 0.030 (8), 0.0070 (16, the default), 0.0018 (32), 0.0007 (64); the
    table adds ~1e-4 in transmittance."""
    o, d = limb_rays([0.0, 3.0, 8.0, 15.0, 25.0, 40.0], [0.0, 45.0, 80.0, 88.0, 92.0])
    exact = ref.exact(o, d, SUN, ATM, steps=4000)
    lut = earth_lut()
    cheap = ref.march(o, d, SUN, ATM, atmosphere.DEFAULT_SAMPLES, lut)
    assert np.max(np.abs(cheap - exact)) < 0.01 * np.max(exact)
    assert np.max(np.abs(ref.march(o, d, SUN, ATM, 64, lut) - exact)) < 0.0015 * np.max(exact)


def test_day_limb_is_blue_terminator_red_night_dark():
    day = ref.exact(*limb_rays([10.0, 20.0, 30.0], [0.0, 30.0]), SUN, ATM, steps=4000)
    assert np.all(day[:, 2] > day[:, 1]) and np.all(day[:, 1] > day[:, 0])          # blue > green > red
    dusk = ref.exact(*limb_rays([2.0, 10.0, 20.0], [95.0]), SUN, ATM, steps=4000)
    assert np.all(dusk[:, 0] > dusk[:, 2])                                          # red beyond the terminator
    assert np.all(dusk[:, 0] / dusk[:, 2] > 1.5 * day[:3, 0] / day[:3, 2])
    lut = earth_lut()
    night = ref.march(*limb_rays([0.0, 10.0, 30.0, 60.0], [120.0, 180.0]), SUN, ATM, 16, lut)
    assert np.all(night == 0.0)
    assert np.all(ref.march(*limb_rays([75.0], [0.0]), SUN, ATM, 16, lut) == 0.0)    # above the shell


def test_bad_parameters_name_the_field():
    with pytest.raises(ValueError, match="atmosphere.top"):
        atmosphere.pack(dict(ATM, top=R - 1))
    with pytest.raises(ValueError, match="atmosphere.mie_g"):
        atmosphere.pack(dict(ATM, mie_g=1.0))
    with pytest.raises(ValueError, match="atmosphere.rayleigh"):
        atmosphere.pack(dict(ATM, rayleigh=(1, 2)))
    with pytest.raises(ValueError, match="samples"):
        atmosphere.pack(ATM, samples=0)
    with pytest.raises(ValueError, match="atmosphere.mie_height: missing"):
        atmosphere.pack({k: v for k, v in ATM.items() if k != "mie_height"})
    block = np.frombuffer(atmosphere.pack(ATM, 16, scale=1e-3), np.float32).reshape(5, 4)
    assert block.shape == (5, 4) and block[1, 3] == 16 and block[3, 0] == pytest.approx(1000.0)
    with pytest.raises(ValueError, match="eye_km"):
        atmosphere.pack(ATM, eye_km=(0, np.inf, 0))


def _disc_rays(n, turn_deg, seed=1):
    """n rays from 6 radii through points uniform over the shell's projected disc, the Sun turn_deg from the
    eye's direction: (eye, directions, sun, the shell's cosines mu_top, mu_sun and cos(view, Sun))."""
    top = ATM["top"]
    rng = np.random.default_rng(seed)
    eye = np.array([0.0, 0.0, 6 * R])
    t = np.radians(turn_deg)
    sun = np.array([np.sin(t), 0.0, np.cos(t)])
    u = rng.uniform(-1, 1, (4 * n, 2)) * top
    u = u[np.einsum("ij,ij->i", u, u) < top * top][:n]
    target = np.c_[u, np.sqrt(top * top - np.einsum("ij,ij->i", u, u))]
    d = target - eye
    d /= np.linalg.norm(d, axis=1)[:, None]
    b = d @ eye
    p = eye + (-b - np.sqrt(b * b - (eye @ eye - top * top)))[:, None] * d
    nrm = p / np.linalg.norm(p, axis=1)[:, None]
    return eye, d, sun, -np.einsum("ij,ij->i", nrm, d), nrm @ sun, d @ sun


@pytest.mark.parametrize("turn", [0.0, 50.0, 100.0])
def test_shell_material_law_against_fine_quadrature(turn):
    """core.atmosphere.plane_parallel (what the EEVEE/Cycles shell shows) over the Earth's disc from 6 radii:
    the disc-summed I/F per channel within 6 % of the fine quadrature's (measured 0.3-4.0 %), every ray whose
    zenith cosine at the ground exceeds 0.3 within 0.04 of the brightest value (measured 0.031); in the limb band
    the plane-parallel layer is up to 0.35 of the brightest value off (docs/engines.md)."""
    eye, d, sun, mu_top, mu_sun, c = _disc_rays(48, turn)
    fine = ref.exact(np.tile(eye, (len(d), 1)), d, sun, ATM, steps=1000)
    shell = atmosphere.plane_parallel(ATM, mu_top, mu_sun, c)
    assert np.allclose(shell.sum(0), fine.sum(0), rtol=0.06), (shell.sum(0) / fine.sum(0))
    ground_mu = np.sqrt(np.maximum(1.0 - atmosphere.shell_constants(ATM)["top_squared"] * (1 - mu_top ** 2), 0.0))
    inner = ground_mu > 0.3
    assert inner.sum() >= 30
    worst = np.abs(shell - fine)[inner].max() / fine.max()
    assert worst <= 0.04, worst


def test_shell_material_law_limits():
    """Night side 0; above the ground it fades with the tangent height (e^-1 per H_R); optically thin at the
    zenith: pi (tau_R PR + tau_Ms PM) (1/mu + 1/mu0) mu0/(mu + mu0) to first order = pi (tau_R PR + tau_Ms PM)."""
    k = atmosphere.shell_constants(ATM)
    assert np.all(atmosphere.plane_parallel(ATM, [1.0, 0.5, 0.05], [-0.01, -0.5, -1.0], [0.0, 0.3, -0.9]) == 0)
    top2 = k["top_squared"]
    grazing = np.sqrt(1.0 - 1.0 / top2)                              # the ray tangent to the ground
    above = np.sqrt(1.0 - (1.0 + ATM["rayleigh_height"] / R) ** 2 / top2)   # tangent 8 km up
    at, up = atmosphere.plane_parallel(ATM, [grazing, above], [0.7, 0.7], [0.2, 0.2])
    assert up == pytest.approx(at * np.exp(-1.0), rel=1e-6)
    zenith = atmosphere.plane_parallel(ATM, [1.0], [1.0], [-1.0])[0]
    pr, pm = 3 / (16 * np.pi) * 2, 3 / (8 * np.pi) * (1 - 0.64) * 2 / (2.64 * 1.8 ** 3)
    thin = np.pi * (np.array(k["tau_rayleigh"]) * pr + k["tau_mie_scattering"] * pm)
    assert zenith == pytest.approx(thin, rel=0.3)                    # tau up to 0.27: first order only
    assert zenith[2] > zenith[1] > zenith[0]                         # blue day side
