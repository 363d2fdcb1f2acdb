"""Solar limb darkening from Neckel & Labs (1994), and a faint glare around the disc.

I(mu)/I(1) = sum_k a_k mu^k, k = 0..5, mu = cos(angle between the surface normal and the line
of sight).  Rows of Neckel & Labs 1994 (Sol. Phys. 153, 91), Table 1, as carried by the Swedish
Solar Telescope pipeline (ISP-SST/sstred red_neckel_coefficients.pro, which also gives the
disc-mean/centre ratio of each row) and, for the same three rows, the Expanse sky shader for
Unity HDRP (found by exact-string search): 669.40 nm (R), 541.76 nm (G), 445.125 nm (B).
The shader's factor is I(mu) / (disc mean of I), so the disc's total brightness is unchanged.
"""
from __future__ import annotations

import math

import numpy as np

from . import floats

WAVELENGTHS_NM = (669.40, 541.76, 445.125)
# a0 .. a5 per row (R, G, B)
COEFFICIENTS = np.array([
    [0.34685, 1.37539, -2.04425, 2.70493, -1.94290, 0.55999],
    [0.26073, 1.27428, -1.30352, 1.47085, -0.96618, 0.26384],
    [0.15248, 1.38517, -1.49615, 1.99886, -1.48155, 0.44119],
])
PUBLISHED_DISC_MEAN = (0.8360, 0.8002, 0.7596)     # the table's last column, same rows
SUN_RADIUS_KM = 695_700.0                          # IAU 2015 Resolution B3 nominal solar radius


def ratio(mu):
    """I(mu)/I(1) per channel, (n, 3), mu clamped to [0, 1]."""
    m = np.clip(np.atleast_1d(np.asarray(mu, dtype=np.float64)), 0.0, 1.0)
    powers = m[:, None] ** np.arange(6)[None, :]
    return powers @ COEFFICIENTS.T


def disc_mean():
    """Area mean of I/I(1) over the disc, 2 int_0^1 I(mu) mu dmu = 2 sum_k a_k/(k + 2), (3,)."""
    return 2.0 * COEFFICIENTS @ (1.0 / (np.arange(6) + 2.0))


def factor(mu):
    """The shader's multiplier: I(mu) / disc mean, (n, 3)."""
    return ratio(mu) / disc_mean()[None, :]


def _normalised_values():
    """a_k / disc mean: the block's first six rows (k = 0..5; r, g, b, 0) as 24 floats, computed once
    (COEFFICIENTS is a constant)."""
    rows = _rows.get("a")
    if rows is None:
        a = (COEFFICIENTS / disc_mean()[:, None]).T
        rows = _rows["a"] = tuple(v for row in a.tolist() for v in (*row, 0.0))
    return rows


_rows = {}


def pack(sun_radius_rad, glare_strength=0.0, glare_extent=4.0, centre=(0.0, 0.0, -1.0)):
    """The GluLimb uniform block (shaders/limb.glsl), float32 (8, 4): a_k / disc mean per channel,
    then (Sun angular radius rad, glare strength at the limb, glare extent in Sun radii, 0), then
    the Sun's centre in view space (for the glare draw)."""
    return np.array(block_values(sun_radius_rad, glare_strength, glare_extent, centre), dtype=np.float32).reshape(8, 4)


def block_values(sun_radius_rad, glare_strength=0.0, glare_extent=4.0, centre=(0.0, 0.0, -1.0)):
    """pack()'s 32 values, checked, as float64 Python floats in the block's order (the draw casts them to float32
    with struct, the same rounding, without NumPy's per-call cost each frame)."""
    # Range checks with plain floats (NaN fails every comparison): the draw packs a block each frame.
    if not 0.0 < sun_radius_rad <= 0.5:
        raise ValueError(f"sun_radius_rad: must be in (0, 0.5], got {sun_radius_rad!r}")
    if not 0.0 <= glare_strength <= 1.0:
        raise ValueError(f"glare_strength: must be in [0, 1], got {glare_strength!r}")
    if not 1.0 <= glare_extent <= 1000.0:
        raise ValueError(f"glare_extent: must be in [1, 1000], got {glare_extent!r}")
    if glare_strength > 0 and glare_extent <= 1.0:
        raise ValueError("glare_extent: must be > 1 when glare_strength > 0")
    xyz = floats.xyz(centre)
    if len(xyz) != 3 or not all(map(math.isfinite, xyz)) or not any(xyz):
        raise ValueError(f"centre: expected 3 finite numbers, not all 0, got {centre!r}")
    return _normalised_values() + (float(sun_radius_rad), float(glare_strength), float(glare_extent), 0.0,
                                   xyz[0], xyz[1], xyz[2], 0.0)


def glare(theta, sun_radius_rad, strength, extent):
    """Glare (n,) at angle theta (rad) from the disc centre: strength at the limb, falling as
    1/x^2 - 1/X^2 (x = theta/radius, X = extent), zero inside the disc and beyond X radii."""
    x = np.atleast_1d(np.asarray(theta, dtype=np.float64)) / sun_radius_rad
    if strength <= 0:
        return np.zeros(x.shape)
    inv2 = 1.0 / extent ** 2
    val = strength * (1.0 / np.maximum(x, 1.0) ** 2 - inv2) / (1.0 - inv2)
    return np.where((x > 1.0) & (x < extent), val, 0.0)
