"""glu_reflectance (shaders/photometry.glsl) on the GPU against glsl_reference.photometry, every body's law,
random and hard cases (phase 0 and 180 deg, grazing incidence and emission, the terminator), eps = 2^-23.

Tolerance per sample: |gpu - ref| <= 1e-30 + ref * (32 eps + 4 eps (k |log2 mu0| + |k - 1| |log2 mu|)
+ 0.921 * 8 eps * sum |c_i| x^i): the two pow() as exp2(y log2 x), the phase polynomial's Horner sum (its
terms cancel: sum |c_i| x^i reaches 3e4 for Venus) through 10^(-0.4 m)."""
import math

import numpy as np
import pytest

from glsl_reference import photometry as ref
from gluniverse_addon.core import photometry
from support import magnitudes

pytestmark = pytest.mark.gpu
EPS = 2.0 ** -23


def _samples(n):
    rng = np.random.default_rng(11)
    mu0 = rng.uniform(-0.1, 1.0, n)
    mu = rng.uniform(0.0, 1.0, n)
    alpha = rng.uniform(0.0, math.pi, n)
    hard_mu0 = [0.0, -1e-30, 1e-7, -1e-7, 1e-4, 1.0, 1.0, 0.5, 1e-3, 1.0]
    hard_mu = [1.0, 1.0, 0.3, 0.3, 1.0, 1e-3, 1.0, 0.0, 1e-3, 1.0]
    hard_alpha = [0.0, 0.0, math.pi / 2, math.pi / 2, 1.5, 1.5, 0.0, 1.0, math.pi, math.pi]
    return (np.concatenate([mu0, hard_mu0]).astype(np.float32).astype(np.float64),
            np.concatenate([mu, hard_mu]).astype(np.float32).astype(np.float64),
            np.concatenate([alpha, hard_alpha]).astype(np.float32).astype(np.float64))


@pytest.mark.parametrize("body", list(magnitudes.RANGES_DEG) + ["Pluto"])
def test_reflectance_matches_the_reference(gpu_ready, body):
    from gluniverse_addon import gpu_eval_terms
    law = photometry.law(body)
    scale = float(np.float32(law.geometric_albedo / law.full_disc))
    mu0, mu, alpha = _samples(40_000)
    block = photometry.pack(law, scale, 1.0)
    g = gpu_eval_terms.reflectance(mu0, mu, alpha, block)
    c = np.array(law.phase_mag, dtype=np.float32).astype(np.float64)
    amax = float(np.float32(math.radians(law.alpha_max_deg)))
    r = ref.reflectance(mu0, mu, alpha, scale=scale, L=float(np.float32(law.lommel_seeliger)),
                        k=float(np.float32(law.minnaert_k)), coefficients=c, alpha_max=amax)
    x = np.minimum(alpha, amax) / math.pi
    spread = sum(abs(ci) * x ** (i + 1) for i, ci in enumerate(c))
    k = law.minnaert_k
    logs = k * np.abs(np.log2(np.maximum(mu0, 1e-38))) + abs(k - 1) * np.abs(np.log2(np.maximum(mu, 1e-38)))
    tol = 1e-30 + r * (32 * EPS + 4 * EPS * logs + 0.921 * 8 * EPS * spread)
    assert np.all(np.isfinite(g))
    assert np.all(g[(mu0 <= 0) | (mu <= 0)] == 0.0)                  # unlit or unseen: nothing
    ratio = np.max(np.abs(g - r) / tol)
    print(f"{body}: worst error / tolerance {ratio:.3f}, max relative {np.max(np.abs(g - r) / np.maximum(r, 1e-30)):.1e}")
    assert ratio <= 1.0, ratio
    # phase 180 deg is held at alpha_max: the same value as there
    assert g[-1] == pytest.approx(float(ref.reflectance(1.0, 1.0, amax, scale=scale, L=law.lommel_seeliger,
                                                        k=law.minnaert_k, coefficients=c, alpha_max=amax)), rel=1e-3)
