"""The precise ephemeris: JPL DE421 read with jplephem (Folkner et al. 2008, IPN PR 42-178).

The kernel `de421.bsp` (17 MB, 1899-07-29 .. 2053-10-09) is looked up, in this order, at
$GLU_DE421, in the add-on's own `data/` folder, and in the `skyfield-data` package.
Positions are geometric, km, in the J2000 ecliptic of the scene (the ICRF rotated by the
IAU 1976 obliquity, as core.frames does); light-time is the caller's business.
When jplephem or the kernel is missing every call raises PreciseModelNotInstalled, a
ValueError whose message starts with "model:" and says what to install.
"""
from __future__ import annotations

import os
from functools import cache
from pathlib import Path

import numpy as np

from .frames import ECLIPTIC_FROM_EQUATORIAL

KERNEL_NAME = "de421.bsp"
RANGE = (2414864.5, 2471184.5)         # JD TDB covered by every DE421 segment
_ADDON_DATA = Path(__file__).resolve().parent.parent / "data"
# NAIF ids: planet barycentres 1-9, the Sun 10; the bodies themselves where DE421 has them.
_FROM_SSB = {"Sun": ((0, 10),), "Mercury": ((0, 1), (1, 199)), "Venus": ((0, 2), (2, 299)),
             "Earth": ((0, 3), (3, 399)), "Moon": ((0, 3), (3, 301)), "Mars": ((0, 4), (4, 499)),
             "Jupiter": ((0, 5),), "Saturn": ((0, 6),), "Uranus": ((0, 7),), "Neptune": ((0, 8),),
             "Pluto": ((0, 9),), "EMB": ((0, 3),)}


class PreciseModelNotInstalled(ValueError):
    """jplephem or the DE421 kernel is missing; the message says what to install."""


def _candidates():
    env = os.environ.get("GLU_DE421")
    if env:
        yield Path(env)
    yield _ADDON_DATA / KERNEL_NAME
    try:
        import skyfield_data
    except ImportError:
        return
    root = Path(skyfield_data.__file__).resolve().parent
    yield root / "data" / KERNEL_NAME
    yield from root.rglob(KERNEL_NAME)


def kernel_path() -> Path:
    """Where de421.bsp is; PreciseModelNotInstalled when nowhere."""
    for path in _candidates():
        if path.is_file():
            return path
    raise PreciseModelNotInstalled(
        "model: the precise model 'de421' is not installed: no de421.bsp found "
        "($GLU_DE421, the add-on's data/ folder, or `pip install skyfield-data`)")


@cache
def _kernel():
    try:
        from jplephem.spk import SPK
    except ImportError:
        raise PreciseModelNotInstalled(
            "model: the precise model 'de421' is not installed: the jplephem package is missing "
            "(`pip install jplephem`)") from None
    return SPK.open(str(kernel_path()))


def require() -> None:
    """Raise PreciseModelNotInstalled unless DE421 can be read here."""
    _kernel()


def available() -> bool:
    """True when positions from DE421 can be computed here."""
    try:
        _kernel()
    except PreciseModelNotInstalled:
        return False
    return True


def status() -> str:
    """One line for the UI: where the precise model comes from, or why it is not installed."""
    try:
        _kernel()
    except PreciseModelNotInstalled as exc:
        return str(exc).removeprefix("model: ")
    return f"precise model: JPL DE421 ({kernel_path()})"


def in_range(jd_tdb) -> bool:
    jd = np.asarray(jd_tdb, dtype=np.float64)
    return bool(np.all((jd >= RANGE[0]) & (jd <= RANGE[1])))


def barycentric_equatorial(name: str, jd_tdb) -> np.ndarray:
    """Position relative to the solar-system barycentre, (3, n) km, ICRF axes."""
    if name not in _FROM_SSB:
        raise ValueError(f"body: unknown body {name!r} (known: {', '.join(_FROM_SSB)})")
    k = _kernel()
    jd = np.atleast_1d(np.asarray(jd_tdb, dtype=np.float64))
    if not in_range(jd):
        raise ValueError(f"jd_tdb: outside the DE421 range {RANGE[0]} .. {RANGE[1]} (1899-07-29 .. 2053-10-09)")
    out = np.zeros((3, jd.size))
    for segment in _FROM_SSB[name]:
        out = out + k[segment].compute(jd)
    return out


def position(name: str, jd_tdb, center: str = "Sun") -> np.ndarray:
    """Geometric position of `name` relative to `center` (any DE421 body), (n, 3) km, J2000 ecliptic."""
    v = barycentric_equatorial(name, jd_tdb) - barycentric_equatorial(center, jd_tdb)
    return (ECLIPTIC_FROM_EQUATORIAL @ v).T
