"""Saturn's main rings: geometry at a date, a radial profile from published data, and the optics.

Frame: the ring plane is Saturn's equatorial plane, its normal Saturn's IAU pole at the date
(rotation.orientation, J2000 ecliptic).  Ring and planet functions take points relative to
Saturn's centre in any frame and length unit, together with the pole in that frame.

Optics (single scattering in a thin classical layer; Chandrasekhar 1960, as used for the rings by
Cuzzi et al. 1984 and Dones et al. 1993):
    lit side:   I/F = w P(a)/4 mu0/(mu + mu0) (1 - exp(-tau (1/mu + 1/mu0)))
    unlit side: I/F = w P(a)/4 mu0/(mu - mu0) (exp(-tau/mu) - exp(-tau/mu0))
with mu = |n.V|, mu0 = |n.L|, tau the normal optical depth, w the particle albedo and P the phase
function of a Lambert sphere at phase angle a (cos a = L.V), P = 8/(3 pi) (sin a + (pi - a) cos a),
normalised so that an isotropic scatterer has P = 1: macroscopic icy particles back-scatter
(P(0) = 8/3) and the unlit side, seen at high phase, is dim.
Direct transmission along a slant path: exp(-tau/mu).

Under the physical photometry (photometry = "physical") P is the ring particles' measured phase law
instead: Dones, Cuzzi & Showalter (1993)'s power law P = C ((pi - a) / pi)^n with n = 3.3 (Voyager
photometry of the A ring), C = 2 pi^n / int_0^pi b^n sin b db so that P averages 1 over the sphere,
times Hapke's (1986) shadow-hiding opposition surge 1 + B0 / (1 + tan(a / 2) / h) (French et al. 2007
compare it with the rings at true opposition); B0 and h are fitted to Mallama & Hilton (2018) eq. 10,
the albedos kept as published (docs/lighting.md "Saturn's rings").
"""
from __future__ import annotations

import math
import struct

import numpy as np

from . import bodies, floats, rotation

PHASE_EXPONENT = 3.3     # Dones et al. 1993's power-law phase function (shaders/rings.glsl GLU_RING_PHASE_N)
# The physical photometry's constants: the scale of the table's albedos (1: as published; a free fit gives 0.98),
# the opposition surge's amplitude B0 and width h (rad) fitted to Mallama & Hilton 2018 eq. 10 (scripts/fit_rings.py).
PHYSICAL_ALBEDO_SCALE = 1.0
SURGE_AMPLITUDE = 0.57
SURGE_WIDTH = 0.0117
MU_MIN = 1e-6            # |cos| floor: edge-on views and a Sun in the ring plane stay finite
TABLE_TEXELS = 2048      # 30.4 km per texel: the 325 km Encke Gap spans 10 texels
R_IN_KM = 74_491.0       # C ring inner edge (PDS Ring-Moon Systems Node, saturn_tables.html)
R_OUT_KM = 136_775.0     # A ring outer edge (PDS RMS Node; glyphweb Cassini Division page)

# Broad regions: (name, inner km, outer km, normal optical depth, albedo (r, g, b), source).
# Optical depths: PDS RMS Node "Vital Statistics for Saturn's Rings" (C ring 0.05-0.35, B1 1.1-1.5,
# B2 1.5 and >4, B3 median 3.6, B4 2-3, B5 0.5->5); Cassini Division ~0.1 and A ring ~0.5 are the
# representative values of Colwell et al. 2009 ("The Structure of Saturn's Rings", Saturn from
# Cassini-Huygens ch. 13).  Albedos: representative, A/B particles bright and reddish, C ring and
# Cassini Division particles darker and greyer (Cuzzi et al. 2009, ibid. ch. 15) [approximate].
_BRIGHT = (0.60, 0.52, 0.42)
_DARK = (0.25, 0.23, 0.21)
REGIONS = (
    ("C ring", R_IN_KM, 91_975.0, 0.10, _DARK, "PDS RMS Node"),
    ("B1", 91_975.0, 99_000.0, 1.3, _BRIGHT, "PDS RMS Node"),
    ("B2", 99_000.0, 104_000.0, 2.5, _BRIGHT, "PDS RMS Node"),
    ("B3", 104_000.0, 110_000.0, 3.6, _BRIGHT, "PDS RMS Node"),
    ("B4", 110_000.0, 116_500.0, 2.5, _BRIGHT, "PDS RMS Node"),
    ("B5", 116_500.0, 117_570.0, 1.5, _BRIGHT, "PDS RMS Node"),
    ("Cassini Division", 117_570.0, 122_170.0, 0.10, _DARK, "PDS RMS Node; glyphweb; Colwell et al. 2009"),
    ("A ring", 122_170.0, R_OUT_KM, 0.5, _BRIGHT, "glyphweb; Colwell et al. 2009"),
)
# Clear gaps (tau = 0): PDS RMS Node (Colombo, Maxwell); Cuzzi et al. 1984 table V via
# fossilhunters.xyz and CICLOPS PIA08295 (Encke 133,570 km centre, 325 km wide; Keeler 136,530, ~40).
GAPS = (
    ("Colombo Gap", 77_748.0, 77_926.0),
    ("Maxwell Gap", 87_343.0, 87_610.0),
    ("Encke Gap", 133_570.0 - 162.5, 133_570.0 + 162.5),
    ("Keeler Gap", 136_530.0 - 20.0, 136_530.0 + 20.0),
)


def pole(jd_tdb):
    """Unit ring-plane normal (Saturn's IAU north pole) in the J2000 ecliptic, (3,)."""
    return rotation.orientation("Saturn", jd_tdb)[:, 2]


def radii_km():
    """(Saturn equatorial, Saturn polar, ring inner, ring outer) radii in km."""
    s = bodies.get("Saturn")
    return s.radius_equatorial_km, s.radius_polar_km, R_IN_KM, R_OUT_KM


def region_values(r_km):
    """Normal optical depth (n,) and albedo (n, 3) of the published regions at radii r_km (0 outside)."""
    r = np.atleast_1d(np.asarray(r_km, dtype=np.float64))
    tau = np.zeros(r.shape)
    albedo = np.zeros(r.shape + (3,))
    for _, r0, r1, t, colour, _ in REGIONS:
        sel = (r >= r0) & (r < r1)
        tau[sel] = t
        albedo[sel] = colour
    for _, r0, r1 in GAPS:
        tau[(r >= r0) & (r < r1)] = 0.0
    return tau, albedo


def texel_radii(n=TABLE_TEXELS):
    """Radii (km) of the table's texel centres."""
    return R_IN_KM + (np.arange(n) + 0.5) / n * (R_OUT_KM - R_IN_KM)


def profile(n=TABLE_TEXELS):
    """The 1-D radial table (n, 4) float64: albedo r, g, b and normal optical depth, each texel the
    mean over its width (16 sub-samples), so gaps narrower than a texel still thin it."""
    if not (isinstance(n, (int, np.integer)) and 16 <= n <= 16384):
        raise ValueError(f"n: texel count must be an integer in [16, 16384], got {n!r}")
    sub = 16
    r = R_IN_KM + (np.arange(n * sub) + 0.5) / (n * sub) * (R_OUT_KM - R_IN_KM)
    tau, albedo = region_values(r)
    table = np.empty((n, 4))
    table[:, :3] = albedo.reshape(n, sub, 3).mean(axis=1)
    table[:, 3] = tau.reshape(n, sub).mean(axis=1)
    return table


def sample(table, r, r_in=R_IN_KM, r_out=R_OUT_KM):
    """Linear interpolation of the table at radii r (same unit as r_in, r_out): (n, 4); zero outside."""
    table = np.asarray(table, dtype=np.float64)
    r = np.atleast_1d(np.asarray(r, dtype=np.float64))
    n = table.shape[0]
    centres = (np.arange(n) + 0.5) / n
    u = (r - r_in) / (r_out - r_in)
    out = np.stack([np.interp(u, centres, table[:, k]) for k in range(4)], axis=-1)
    out[(u < 0) | (u > 1)] = 0.0
    return out


def transmission(tau, mu):
    """Direct transmission exp(-tau / max(|mu|, MU_MIN)) of a slant path through the layer."""
    mu = np.maximum(np.abs(np.asarray(mu, dtype=np.float64)), MU_MIN)
    return np.exp(-np.asarray(tau, dtype=np.float64) / mu)


def reflectance(albedo, tau, mu_v, mu_s):
    """Single-scattering I/F (n, 3) of the ring layer for an isotropic phase function (multiply by
    phase()); mu_v = n.V and mu_s = n.L with signs (same sign: the lit side is seen; opposite:
    the unlit side, light transmitted)."""
    albedo = np.atleast_2d(np.asarray(albedo, dtype=np.float64))
    tau = np.atleast_1d(np.asarray(tau, dtype=np.float64))
    mv, ms = np.atleast_1d(mu_v).astype(np.float64), np.atleast_1d(mu_s).astype(np.float64)
    mu, mu0 = np.maximum(np.abs(mv), MU_MIN), np.abs(ms)
    lit = mv * ms >= 0
    out = np.zeros(np.broadcast_shapes(tau.shape, mu.shape, mu0.shape))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        front = mu0 / (mu + mu0) * -np.expm1(-tau * (1 / mu + 1 / np.maximum(mu0, MU_MIN)))
        # Unlit side: mu0/(mu - mu0) (e^-x - e^-y) with x = tau/mu, y = tau/mu0, written as
        # x e^-min(x, y) (1 - e^-|y - x|)/|y - x| (the mu = mu0 limit is x e^-x).
        x, y = tau / mu, tau / np.maximum(mu0, MU_MIN)
        d = np.abs(y - x)
        g = np.where(d > 1e-12, -np.expm1(-d) / np.where(d > 1e-12, d, 1.0), 1.0)
        back = x * np.exp(-np.minimum(x, y)) * g
    out = np.where(lit, front, back)
    out = np.where(mu0 > 0, out, 0.0)
    return 0.25 * albedo * out[..., None]


def phase(cos_alpha):
    """Lambert-sphere phase function (n,) at phase angle alpha (cos_alpha = L.V)."""
    c = np.clip(np.asarray(cos_alpha, dtype=np.float64), -1.0, 1.0)
    a = np.arccos(c)
    return 8.0 / (3.0 * np.pi) * (np.sqrt(1.0 - c * c) + (np.pi - a) * c)


def power_law_norm(n=PHASE_EXPONENT):
    """C of the power law P = C ((pi - a) / pi)^n averaging 1 over the sphere: 2 pi^n / int_0^pi b^n sin b db
    (Gauss-Legendre, 64 nodes: exact to 1e-15 for the smooth integrand)."""
    x, w = np.polynomial.legendre.leggauss(64)
    b = 0.5 * np.pi * (x + 1.0)
    return 2.0 * np.pi ** n / float(0.5 * np.pi * np.sum(w * b ** n * np.sin(b)))


def physical_law(albedo_scale=None, surge_amplitude=None, surge_width=None):
    """(P0, B0, h): the physical phase law's zero-phase value without the surge (C times the albedo scale),
    the surge's amplitude and width (rad), checked; the module's fitted constants by default."""
    s = PHYSICAL_ALBEDO_SCALE if albedo_scale is None else albedo_scale
    b0 = SURGE_AMPLITUDE if surge_amplitude is None else surge_amplitude
    h = SURGE_WIDTH if surge_width is None else surge_width
    for name, v, ok, allowed in (("albedo_scale", s, lambda v: 0.0 < v <= 10.0, "(0, 10]"),
                                 ("surge_amplitude", b0, lambda v: 0.0 <= v <= 10.0, "[0, 10]"),
                                 ("surge_width", h, lambda v: 1e-5 <= v <= 1.0, "[1e-5, 1]")):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not ok(v):
            raise ValueError(f"{name}: must be a number in {allowed}, got {v!r}")
    return float(s) * power_law_norm(), float(b0), float(h)


def physical_phase(cos_alpha, law=None):
    """The physical photometry's ring-particle phase function (n,) times the albedo scale:
    P0 (1 - a / pi)^n (1 + B0 / (1 + tan(a / 2) / h)), law = physical_law()."""
    p0, b0, h = physical_law() if law is None else law
    a = np.arccos(np.clip(np.atleast_1d(np.asarray(cos_alpha, dtype=np.float64)), -1.0, 1.0))
    with np.errstate(divide="ignore"):
        surge = b0 / (1.0 + np.tan(0.5 * a) / h)
    return p0 * (1.0 - a / np.pi) ** PHASE_EXPONENT * (1.0 + surge)


def ring_shadow_on_planet(P, L, n, table, r_in=R_IN_KM, r_out=R_OUT_KM):
    """Fraction (n,) of sunlight reaching points P (relative to Saturn's centre) through the rings.

    The ray P + t L (t > 0) meets the plane n.X = 0 at radius r; the light is exp(-tau(r)/|n.L|).
    Points whose ray leaves through the plane farther out than 4 r_out, parallel rays and rays
    away from the plane see no rings (exact for points within the ring's outer radius)."""
    P = np.atleast_2d(np.asarray(P, dtype=np.float64))
    L = np.broadcast_to(np.asarray(L, dtype=np.float64), P.shape)
    n = np.asarray(n, dtype=np.float64)
    pz, lz = P @ n, L @ n
    crosses = (pz * lz < 0) & (np.abs(pz) < np.abs(lz) * 4.0 * r_out)
    t = np.where(crosses, -pz / np.where(crosses, lz, 1.0), 0.0)
    Q = P + t[:, None] * L
    r = np.linalg.norm(Q - (Q @ n)[:, None] * n, axis=-1)
    tau = sample(table, r, r_in, r_out)[:, 3]
    return np.where(crosses, transmission(tau, lz), 1.0)


def _overlap_fraction(R, r, d):
    """Fraction of a disc of angular radius R hidden by a disc of radius r at separation d."""
    R, r, d = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (R, r, d)))
    out = np.zeros(R.shape)
    point = R <= 0.0                        # a point light: hidden or not
    out[point] = (d[point] < r[point]).astype(np.float64)
    inside = ~point & (d <= np.abs(R - r))
    out[inside] = np.minimum(1.0, (np.minimum(R, r)[inside] / R[inside]) ** 2)
    part = ~point & ~inside & (d < R + r)
    Rp, rp, dp = R[part], r[part], d[part]
    h = np.sqrt(np.maximum(0.0, (Rp + rp - dp) * (dp + Rp - rp) * (dp - Rp + rp) * (dp + Rp + rp))) / (2 * dp)
    d1 = (dp * dp + Rp * Rp - rp * rp) / (2 * dp)
    area = Rp * Rp * np.arctan2(h, d1) + rp * rp * np.arctan2(h, dp - d1) - dp * h
    out[part] = np.clip(area / (np.pi * Rp * Rp), 0.0, 1.0)
    return out


def planet_shadow_on_ring(P, L, n, a, c, sun_radius_rad):
    """Visible fraction (n,) of the Sun's disc from points P past the planet's ellipsoid.

    In the space scaled by 1/a across and 1/c along the pole the ellipsoid is the unit sphere;
    the Sun (angular radius sun_radius_rad) and the sphere (asin(1/|p|)) are discs whose overlap
    hides the light (exact circle-circle area; the Sun's limb darkening is ignored)."""
    P = np.atleast_2d(np.asarray(P, dtype=np.float64))
    L = np.broadcast_to(np.asarray(L, dtype=np.float64), P.shape)
    n = np.asarray(n, dtype=np.float64)

    def scaled(v):
        z = v @ n
        return (v - z[:, None] * n) / a + (z / c)[:, None] * n

    p, d = scaled(P), scaled(L)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    dist = np.linalg.norm(p, axis=-1)
    rho = np.arcsin(np.minimum(1.0, 1.0 / dist))
    to_centre = -p / dist[:, None]
    sep = np.arctan2(np.linalg.norm(np.cross(d, to_centre), axis=-1), np.einsum("ij,ij->i", d, to_centre))
    hidden = _overlap_fraction(sun_radius_rad, rho, sep)
    return np.where(dist > 1.0, 1.0 - hidden, 0.0)


_BLOCK = struct.Struct("=16f")   # GluRings: vec4 centre, pole, radii, table (std140: 16 bytes each)
NO_RINGS = bytes(_BLOCK.size)     # a GluRings block for bodies without rings: no shadow


def _vec3(name, v):
    """(x, y, z) Python floats of a 3-vector (tuple, list or array), each finite."""
    xyz = floats.xyz(v)
    if len(xyz) != 3 or not all(map(math.isfinite, xyz)):       # plain floats: the draw's hot path
        raise ValueError(f"{name}: expected 3 finite numbers, got {v!r}")
    return xyz


def pack(centre, pole_dir, a, c, r_in, r_out, sun_radius_rad, texels=TABLE_TEXELS, law=None):
    """The GluRings uniform block (shaders/rings.glsl) as float32 bytes, checked.

    centre: Saturn's centre in the shading space (eye-relative), pole_dir: unit pole in that space,
    a, c, r_in, r_out: lengths in that space's unit; law: physical_law() for the physical photometry's
    phase law, None for the Lambert sphere's (the report's)."""
    x, y, z = _vec3("centre", centre)
    px, py, pz = _vec3("pole", pole_dir)
    if abs(math.sqrt(px * px + py * py + pz * pz) - 1.0) > 1e-6:
        raise ValueError("pole: must be a unit vector (|pole| within 1e-6 of 1)")
    if not (0 < c <= a < r_in < r_out) or not all(map(math.isfinite, (a, c, r_in, r_out))):
        raise ValueError(f"radii: need 0 < c <= a < r_in < r_out, got a={a}, c={c}, r_in={r_in}, r_out={r_out}")
    if not (0.0 <= sun_radius_rad < 0.1):
        raise ValueError(f"sun_radius_rad: must be in [0, 0.1), got {sun_radius_rad!r}")
    p0, b0, h = (0.0, 0.0, 0.0) if law is None else law
    return _BLOCK.pack(x, y, z, 0.0, px, py, pz, float(sun_radius_rad), float(a), float(c), float(r_in),
                       float(r_out), float(texels), p0, b0, h)
