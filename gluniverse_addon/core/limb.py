"""The Sun's colour across its disc: a 5772 K blackbody darkened toward the limb per wavelength (Neckel &
Labs 1994), in linear sRGB; and a faint glare around the disc.

I(mu)/I(1) = sum_k a_k mu^k, k = 0..5, mu = cos(angle between the surface normal and the line
of sight).  Rows of Neckel & Labs 1994 (Sol. Phys. 153, 91), Table 1, as carried by the Swedish
Solar Telescope pipeline (ISP-SST/sstred red_neckel_coefficients.pro, which also gives the
disc-mean/centre ratio of each row) and, for the same three rows, the Expanse sky shader for
Unity HDRP (found by exact-string search): 669.40 nm (R), 541.76 nm (G), 445.125 nm (B).
factor() is I(mu) / (disc mean of I) per channel at those three rows.

The disc's colour (colour(), the shader's glu_limb_darkening): at every wavelength of the CIE 1931 table
(380-780 nm, 5 nm) the Planck spectrum at SUN_TEMPERATURE_K times I(lambda, mu) / (disc mean of I at
lambda), the coefficients a_k(lambda) linear between the 30 rows of Neckel & Labs' Table 1, summed against
the colour matching functions and taken to linear sRGB.  The polynomial in mu survives the sum, so the
colour is sum_k C_k mu^k with six rgb coefficients.  Normalised so the disc's mean colour (the
blackbody's, since every wavelength's factor averages to 1 over the disc) has luminance Y = 1.
"""
from __future__ import annotations

import math
import struct

import numpy as np

from . import cie1931, floats

WAVELENGTHS_NM = (669.40, 541.76, 445.125)
# a0 .. a5 per row (R, G, B)
COEFFICIENTS = np.array([
    [0.34685, 1.37539, -2.04425, 2.70493, -1.94290, 0.55999],
    [0.26073, 1.27428, -1.30352, 1.47085, -0.96618, 0.26384],
    [0.15248, 1.38517, -1.49615, 1.99886, -1.48155, 0.44119],
])
PUBLISHED_DISC_MEAN = (0.8360, 0.8002, 0.7596)     # the table's last column, same rows
SUN_RADIUS_KM = 695_700.0                          # IAU 2015 Resolution B3 nominal solar radius
SUN_TEMPERATURE_K = 5772.0                         # IAU 2015 Resolution B3 nominal effective temperature
# Neckel & Labs (1994) Table 1 (the same source): wavelength nm, a0 .. a5, disc mean / centre.
NECKEL_LABS_1994 = np.array([
    [303.327, 0.08011, 0.70695, 0.49910, -0.31080, -0.02177, 0.04642, 0.6826],
    [310.843, 0.08160, 0.71609, 0.69685, -0.87703, 0.47008, -0.08760, 0.6883],
    [320.468, 0.08833, 0.77285, 0.65382, -1.04647, 0.72921, -0.19775, 0.6985],
    [329.897, 0.09188, 0.92459, 0.19604, -0.39546, 0.23599, -0.05303, 0.7116],
    [349.947, 0.11012, 1.02168, -0.10924, -0.00055, -0.08688, 0.06487, 0.7260],
    [365.875, 0.12828, 1.04969, 0.17482, -1.13371, 1.23882, -0.45990, 0.7445],
    [374.086, 0.12579, 0.85402, 0.54601, -1.15048, 0.88928, -0.26462, 0.7288],
    [390.915, 0.12995, 0.91836, -0.07566, 0.19149, -0.28712, 0.12298, 0.7204],
    [401.970, 0.12323, 1.08648, -0.43974, 0.45912, -0.32759, 0.09850, 0.7303],
    [416.319, 0.12814, 1.19947, -0.84407, 1.07201, -0.79537, 0.23982, 0.7380],
    [427.930, 0.14249, 1.28796, -1.19564, 1.68603, -1.36658, 0.44572, 0.7495],
    [443.885, 0.16220, 1.24893, -0.92165, 0.89978, -0.50148, 0.11220, 0.7588],
    [445.125, 0.15248, 1.38517, -1.49615, 1.99886, -1.48155, 0.44119, 0.7596],
    [457.345, 0.16604, 1.38544, -1.52275, 2.00232, -1.45969, 0.42864, 0.7651],
    [477.427, 0.19571, 1.30551, -1.25845, 1.50626, -1.05472, 0.30570, 0.7751],
    [492.905, 0.20924, 1.30798, -1.20411, 1.21505, -0.67196, 0.14381, 0.7823],
    [519.930, 0.23695, 1.29927, -1.28034, 1.37760, -0.85054, 0.21706, 0.7925],
    [541.760, 0.26073, 1.27428, -1.30352, 1.47085, -0.96618, 0.26384, 0.8002],
    [559.950, 0.26892, 1.34319, -1.58427, 1.91271, -1.31350, 0.37295, 0.8061],
    [579.880, 0.28392, 1.36896, -1.75998, 2.22154, -1.56074, 0.44630, 0.8125],
    [610.975, 0.30854, 1.36620, -1.83572, 2.33221, -1.63082, 0.45959, 0.8221],
    [640.970, 0.33644, 1.30590, -1.79238, 2.45040, -1.89979, 0.59943, 0.8290],
    [669.400, 0.34685, 1.37539, -2.04425, 2.70493, -1.94290, 0.55999, 0.8360],
    [700.875, 0.37885, 1.25553, -1.70908, 2.19647, -1.59554, 0.47378, 0.8434],
    [748.710, 0.40627, 1.22842, -1.67877, 2.05535, -1.39972, 0.38845, 0.8524],
    [811.760, 0.42977, 1.25182, -1.85164, 2.31949, -1.59101, 0.44155, 0.8621],
    [869.600, 0.45396, 1.25101, -2.02958, 2.75410, -2.02287, 0.59338, 0.8701],
    [948.850, 0.47855, 1.19813, -1.86296, 2.36939, -1.64367, 0.46056, 0.8773],
    [1046.60, 0.49870, 1.21429, -2.06976, 2.80703, -2.05247, 0.60221, 0.8841],
    [1098.95, 0.51149, 1.19354, -2.00174, 2.66936, -1.94981, 0.57715, 0.8890],
])
# CIE XYZ to linear sRGB (IEC 61966-2-1:1999, the published 4-digit matrix; D65 white, no adaptation).
XYZ_TO_SRGB = np.array([[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]])
PLANCK_C2_M_K = 1.438776877e-2                     # hc/k (CODATA 2018)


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


def colour_coefficients():
    """(6, 3) C_k: the disc's linear sRGB colour at mu is sum_k C_k mu^k (module docstring), computed once."""
    hit = _rows.get("colour")
    if hit is None:
        lam = cie1931.WAVELENGTHS_NM
        a = np.stack([np.interp(lam, NECKEL_LABS_1994[:, 0], NECKEL_LABS_1994[:, 1 + k]) for k in range(6)], axis=1)
        mean = 2.0 * a @ (1.0 / (np.arange(6) + 2.0))
        planck = (lam * 1e-9) ** -5 / np.expm1(PLANCK_C2_M_K / (lam * 1e-9 * SUN_TEMPERATURE_K))
        weights = planck[:, None] * (cie1931.XYZ @ XYZ_TO_SRGB.T)
        hit = _rows["colour"] = (a / mean[:, None]).T @ weights / (planck @ cie1931.XYZ[:, 1])
    return hit


def colour(mu, darkening=True):
    """The disc's linear sRGB colour (n, 3) at mu (clamped to [0, 1]); darkening=False: the disc-mean colour
    everywhere (the blackbody's, luminance 1)."""
    m = np.clip(np.atleast_1d(np.asarray(mu, dtype=np.float64)), 0.0, 1.0)
    return (m[:, None] ** np.arange(6)[None, :]) @ _block_rows(darkening)


def _block_rows(darkening):
    """(6, 3): colour_coefficients(), or the disc mean in row 0 alone (a flat disc)."""
    c = colour_coefficients()
    if darkening:
        return c
    flat = np.zeros_like(c)
    flat[0] = 2.0 * (1.0 / (np.arange(6) + 2.0)) @ c
    return flat


def _normalised_values(darkening):
    """The block's first six rows (k = 0..5; r, g, b, 0) as 24 floats, computed once per darkening."""
    rows = _rows.get(darkening)
    if rows is None:
        rows = _rows[darkening] = tuple(v for row in _block_rows(darkening).tolist() for v in (*row, 0.0))
    return rows


_rows = {}
_BLOCK = struct.Struct("=32f")   # GluLimb: vec4 a0..a5, glare, centre (std140: 16 bytes each)


def pack(sun_radius_rad, glare_strength=0.0, glare_extent=4.0, centre=(0.0, 0.0, -1.0), darkening=True):
    """The GluLimb uniform block (shaders/limb.glsl) as float32 bytes, checked: the colour coefficients C_k
    (rgb, 0), then (Sun angular radius rad, glare strength at the limb, glare extent in Sun radii, 0), then the
    Sun's centre in view space and (w) its radius in the same units, |centre| sin(sun_radius_rad)."""
    # Range checks with plain floats (NaN fails every comparison): the draw packs a block each frame.
    if not 0.0 < sun_radius_rad < 0.5 * math.pi:
        raise ValueError(f"sun_radius_rad: must be in (0, pi/2), got {sun_radius_rad!r}")
    if not 0.0 <= glare_strength <= 1.0:
        raise ValueError(f"glare_strength: must be in [0, 1], got {glare_strength!r}")
    if not 1.0 <= glare_extent <= 1000.0:
        raise ValueError(f"glare_extent: must be in [1, 1000], got {glare_extent!r}")
    if glare_strength > 0 and glare_extent <= 1.0:
        raise ValueError("glare_extent: must be > 1 when glare_strength > 0")
    xyz = floats.xyz(centre)
    if len(xyz) != 3 or not all(map(math.isfinite, xyz)) or not any(xyz):
        raise ValueError(f"centre: expected 3 finite numbers, not all 0, got {centre!r}")
    radius = math.sqrt(xyz[0] * xyz[0] + xyz[1] * xyz[1] + xyz[2] * xyz[2]) * math.sin(sun_radius_rad)
    return _BLOCK.pack(*_normalised_values(bool(darkening)), float(sun_radius_rad), float(glare_strength),
                       float(glare_extent), 0.0, xyz[0], xyz[1], xyz[2], radius)


def glare(theta, sun_radius_rad, strength, extent):
    """Glare (n,) at angle theta (rad) from the disc centre: strength at the limb, falling as
    1/x^2 - 1/X^2 (x = theta/radius, X = extent), zero inside the disc and beyond X radii."""
    x = np.atleast_1d(np.asarray(theta, dtype=np.float64)) / sun_radius_rad
    if strength <= 0:
        return np.zeros(x.shape)
    inv2 = 1.0 / extent ** 2
    val = strength * (1.0 / np.maximum(x, 1.0) ** 2 - inv2) / (1.0 - inv2)
    return np.where((x > 1.0) & (x < extent), val, 0.0)
