"""JPL DE421 (from the skyfield-data package) read with jplephem: the positions reference of the tests and benchmarks."""
from functools import cache
from pathlib import Path

import numpy as np

EPSILON = np.radians(84381.448 / 3600.0)
_ECL = np.array([[1, 0, 0], [0, np.cos(EPSILON), np.sin(EPSILON)], [0, -np.sin(EPSILON), np.cos(EPSILON)]])
DE421_RANGE = (2414992.5, 2469807.5)  # 1900-01-01 .. 2050-01-01 (TDB)
NAIF = {"Mercury": 1, "Venus": 2, "Mars": 4, "Jupiter": 5, "Saturn": 6, "Uranus": 7,
        "Neptune": 8, "Pluto": 9, "Sun": 10}


@cache
def kernel():
    from jplephem.spk import SPK
    import skyfield_data
    path = Path(skyfield_data.__file__).parent / "data" / "de421.bsp"
    if not path.exists():
        path = next(Path(skyfield_data.__file__).parent.rglob("de421.bsp"))
    return SPK.open(str(path))


def _ssb(name, jd):
    k = kernel()
    if name == "Earth":
        return k[0, 3].compute(jd) + k[3, 399].compute(jd)
    if name == "Moon":
        return k[0, 3].compute(jd) + k[3, 301].compute(jd)
    if name == "EMB":
        return k[0, 3].compute(jd)
    if name == "Sun":
        return k[0, 10].compute(jd)
    return k[0, NAIF[name]].compute(jd)


def position(name, jd, center="sun"):
    """(n, 3) km, J2000 ecliptic, geometric (no light time)."""
    jd = np.atleast_1d(np.asarray(jd, dtype=np.float64))
    origin = "Sun" if center == "sun" else "Earth"
    v = _ssb(name, jd) - _ssb(origin, jd)
    return (_ECL @ v).T
