"""Solar limb darkening: the published table, the normalisation, the glare (core and reference)."""
import numpy as np
import pytest

from glsl_reference import limb as ref
from gluniverse_addon.core import limb


def test_rows_are_normalised_at_disc_centre():
    """Neckel & Labs' polynomials give I(1)/I(1) = 1: the coefficients of a row sum to 1."""
    assert np.allclose(limb.COEFFICIENTS.sum(axis=1), 1.0, atol=2e-5)


def test_disc_mean_matches_the_published_column():
    """2 int I(mu) mu dmu against the table's own disc-mean/centre column (0.8360, 0.8002, 0.7596)."""
    mu = np.linspace(0, 1, 200_001)
    numeric = 2 * np.trapz(limb.ratio(mu) * mu[:, None], mu, axis=0)
    assert np.allclose(numeric, limb.PUBLISHED_DISC_MEAN, atol=5e-4)
    assert np.allclose(limb.disc_mean(), numeric, atol=1e-9)


def test_limb_is_redder_than_the_centre():
    """Published limb intensities a0: about 0.35 (R), 0.26 (G), 0.15 (B)."""
    edge = limb.ratio(0.0)[0]
    assert np.allclose(edge, [0.34685, 0.26073, 0.15248])
    assert edge[0] > edge[1] > edge[2]


def test_factor_keeps_the_disc_total():
    """Area mean over the projected disc (mu = sqrt(1 - rho^2)) of the shader's factor is 1."""
    rho = np.linspace(0, 1, 400_001)
    mu = np.sqrt(1 - rho ** 2)
    mean = 2 * np.trapz(limb.factor(mu) * rho[:, None], rho, axis=0)
    assert np.allclose(mean, 1.0, atol=1e-4)


def test_core_matches_reference_and_clamps():
    mu = np.linspace(-0.5, 1.5, 2001)
    assert np.allclose(limb.factor(mu), ref.factor(mu, limb.COEFFICIENTS), rtol=1e-13)
    assert np.allclose(limb.factor(-3.0), limb.factor(0.0)) and np.allclose(limb.factor(7.0), limb.factor(1.0))


def test_glare_sized_in_sun_radii_and_off_by_default():
    R = 4.65e-3
    theta = np.linspace(0, 10 * R, 10_001)
    assert np.all(limb.glare(theta, R, 0.0, 4.0) == 0.0)
    g = limb.glare(theta, R, 0.05, 4.0)
    assert np.all(g[theta <= R] == 0) and np.all(g[theta >= 4 * R] == 0)
    assert g.max() == pytest.approx(0.05, rel=1e-3)
    assert np.all(np.diff(g[(theta > R) & (theta < 4 * R)]) < 0)
    assert np.allclose(g, ref.glare(theta, R, 0.05, 4.0), atol=1e-15)


def test_pack_layout_and_bad_inputs():
    block = limb.pack(4.65e-3, 0.05, 4.0)
    assert block.shape == (8, 4) and block.dtype == np.float32
    assert np.allclose(block[:6, :3].T * limb.disc_mean()[:, None], limb.COEFFICIENTS, rtol=1e-6)
    for kwargs, field in ((dict(sun_radius_rad=0.0), "sun_radius_rad"), (dict(sun_radius_rad=1.0), "sun_radius_rad"),
                          (dict(sun_radius_rad=1e-3, glare_strength=-1), "glare_strength"),
                          (dict(sun_radius_rad=1e-3, glare_strength=0.1, glare_extent=1.0), "glare_extent")):
        with pytest.raises(ValueError, match=field):
            limb.pack(**kwargs)
