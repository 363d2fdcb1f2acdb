"""UTC (ISO 8601) <-> Julian date TDB, with the Espenak-Meeus Delta-T model.

Calendar: proleptic Gregorian, as ISO 8601 prescribes (astronomical year numbering,
so 3000 BC is year -2999).  Time scales: UTC is taken as UT1 (|UT1 - UTC| < 0.9 s);
TT = UT1 + Delta-T, with Delta-T from the polynomials of F. Espenak and J. Meeus,
"Five Millennium Canon of Solar Eclipses" (NASA/TP-2006-214141), section 2.6;
TDB = TT + 0.001657 sin g + 0.000014 sin 2g seconds (g: Earth's mean anomaly).
The Moon moves about 0.5 arcsec per second of time, so a 1 s error in Delta-T costs 0.5".
Julian dates are float64 everywhere (never float32: at JD 2.45e6 float32 resolves 0.25 day).
"""
from __future__ import annotations

import math
import re

from .constants import J2000, SECONDS_PER_DAY

_ISO = re.compile(
    r"^\s*(?P<y>[+-]?\d{4,6})-(?P<mo>\d{2})-(?P<d>\d{2})"
    r"(?:[T ](?P<h>\d{2}):(?P<mi>\d{2})(?::(?P<s>\d{2}(?:\.\d+)?))?)?"
    r"\s*(?P<tz>Z|[+-]\d{2}:?\d{2})?\s*$")


def _civil_to_jdn(y, m, d):
    """Julian day number of a proleptic Gregorian date (integer arithmetic, any year)."""
    a = (14 - m) // 12
    yy = y + 4800 - a
    mm = m + 12 * a - 3
    return d + (153 * mm + 2) // 5 + 365 * yy + yy // 4 - yy // 100 + yy // 400 - 32045


def _jdn_to_civil(jdn):
    a = jdn + 32044
    b = (4 * a + 3) // 146097
    c = a - 146097 * b // 4
    d = (4 * c + 3) // 1461
    e = c - 1461 * d // 4
    m = (5 * e + 2) // 153
    day = e - (153 * m + 2) // 5 + 1
    month = m + 3 - 12 * (m // 10)
    year = 100 * b + d - 4800 + m // 10
    return year, month, day


def parse_utc(text: str) -> float:
    """Julian date (UTC) of an ISO 8601 date or date-time; ValueError names what is wrong."""
    if not isinstance(text, str):
        raise ValueError(f"date: expected an ISO 8601 string such as '2024-04-08T18:17:00Z', got {text!r}")
    m = _ISO.match(text)
    if not m:
        raise ValueError(f"date: {text!r} is not ISO 8601 (YYYY-MM-DD[THH:MM[:SS[.fff]]][Z|+HH:MM])")
    y, mo, d = int(m["y"]), int(m["mo"]), int(m["d"])
    h, mi = int(m["h"] or 0), int(m["mi"] or 0)
    s = float(m["s"] or 0.0)
    if not 1 <= mo <= 12:
        raise ValueError(f"date: month must be 01-12 in {text!r}")
    days_in_month = _civil_to_jdn(y + (mo == 12), mo % 12 + 1, 1) - _civil_to_jdn(y, mo, 1)
    if not 1 <= d <= days_in_month:
        raise ValueError(f"date: day must be 01-{days_in_month:02d} in {text!r}")
    if h > 23 or mi > 59 or s >= 61:
        raise ValueError(f"date: time of day out of range in {text!r}")
    offset = 0.0
    tz = m["tz"]
    if tz and tz != "Z":
        sign = -1.0 if tz[0] == "-" else 1.0
        digits = tz[1:].replace(":", "")
        offset = sign * (int(digits[:2]) * 60 + int(digits[2:])) / 1440.0
    return _civil_to_jdn(y, mo, d) - 0.5 + (h * 3600 + mi * 60 + s) / SECONDS_PER_DAY - offset


def format_utc(jd_utc: float) -> str:
    """ISO 8601 text (to the millisecond, 'Z') of a Julian date in UTC."""
    jd = float(jd_utc) + 0.5
    jdn = math.floor(jd)
    ms = round((jd - jdn) * SECONDS_PER_DAY * 1000.0)
    if ms >= SECONDS_PER_DAY * 1000:
        jdn, ms = jdn + 1, ms - int(SECONDS_PER_DAY * 1000)
    y, mo, d = _jdn_to_civil(jdn)
    h, rem = divmod(ms, 3_600_000)
    mi, rem = divmod(rem, 60_000)
    s, milli = divmod(rem, 1000)
    year = f"{y:04d}" if 0 <= y <= 9999 else f"{y:+05d}"
    return f"{year}-{mo:02d}-{d:02d}T{h:02d}:{mi:02d}:{s:02d}.{milli:03d}Z"


# Observed Delta-T (IERS Bulletins, seconds) at 1 January; from 1975 to 2025 these replace
# the polynomials, whose 2005-2050 branch already runs 2 s ahead by 2020.
_OBSERVED = ((1975, 45.48), (1980, 50.54), (1985, 54.34), (1990, 56.86), (1995, 60.78),
             (2000, 63.83), (2005, 64.69), (2010, 66.07), (2015, 67.64), (2020, 69.36),
             (2025, 69.14))


def delta_t(year: float) -> float:
    """TT - UT1 in seconds for a decimal year.

    Observed values (linear between 1 January of the listed years) for 1975-2025; the
    Espenak & Meeus (2006) polynomials elsewhere, with the 2025-2050 branch blended so
    it starts at the last observed value.
    """
    y = float(year)
    first, last = _OBSERVED[0][0], _OBSERVED[-1][0]
    if first <= y <= last:
        years, values = zip(*_OBSERVED)
        i = min(int((y - first) // 5), len(years) - 2)
        w = (y - years[i]) / 5.0
        return values[i] * (1 - w) + values[i + 1] * w
    if last < y < 2050:
        gap = _polynomial(last) - _OBSERVED[-1][1]
        return _polynomial(y) - gap * (2050 - y) / (2050 - last)
    return _polynomial(y)


def _polynomial(y: float) -> float:
    """Espenak & Meeus (2006) Delta-T polynomials."""
    if y < -500:
        u = (y - 1820) / 100
        return -20 + 32 * u * u
    if y < 500:
        u = y / 100
        return (10583.6 - 1014.41 * u + 33.78311 * u**2 - 5.952053 * u**3 - 0.1798452 * u**4
                + 0.022174192 * u**5 + 0.0090316521 * u**6)
    if y < 1600:
        u = (y - 1000) / 100
        return (1574.2 - 556.01 * u + 71.23472 * u**2 + 0.319781 * u**3 - 0.8503463 * u**4
                - 0.005050998 * u**5 + 0.0083572073 * u**6)
    if y < 1700:
        t = y - 1600
        return 120 - 0.9808 * t - 0.01532 * t**2 + t**3 / 7129
    if y < 1800:
        t = y - 1700
        return 8.83 + 0.1603 * t - 0.0059285 * t**2 + 0.00013336 * t**3 - t**4 / 1174000
    if y < 1860:
        t = y - 1800
        return (13.72 - 0.332447 * t + 0.0068612 * t**2 + 0.0041116 * t**3 - 0.00037436 * t**4
                + 0.0000121272 * t**5 - 0.0000001699 * t**6 + 0.000000000875 * t**7)
    if y < 1900:
        t = y - 1860
        return 7.62 + 0.5737 * t - 0.251754 * t**2 + 0.01680668 * t**3 - 0.0004473624 * t**4 + t**5 / 233174
    if y < 1920:
        t = y - 1900
        return -2.79 + 1.494119 * t - 0.0598939 * t**2 + 0.0061966 * t**3 - 0.000197 * t**4
    if y < 1941:
        t = y - 1920
        return 21.20 + 0.84493 * t - 0.076100 * t**2 + 0.0020936 * t**3
    if y < 1961:
        t = y - 1950
        return 29.07 + 0.407 * t - t**2 / 233 + t**3 / 2547
    if y < 1986:
        t = y - 1975
        return 45.45 + 1.067 * t - t**2 / 260 - t**3 / 718
    if y < 2005:
        t = y - 2000
        return (63.86 + 0.3345 * t - 0.060374 * t**2 + 0.0017275 * t**3 + 0.000651814 * t**4
                + 0.00002373599 * t**5)
    if y < 2050:
        t = y - 2000
        return 62.92 + 0.32217 * t + 0.005589 * t**2
    if y < 2150:
        return -20 + 32 * ((y - 1820) / 100) ** 2 - 0.5628 * (2150 - y)
    u = (y - 1820) / 100
    return -20 + 32 * u * u


def _decimal_year(jd):
    return 2000.0 + (jd - J2000) / 365.25


def tdb_minus_tt(jd) -> float:
    g = math.radians(357.53 + 0.98560028 * (jd - J2000))
    return 0.001657 * math.sin(g) + 0.000014 * math.sin(2 * g)


def utc_to_tdb(jd_utc: float) -> float:
    jd_tt = jd_utc + delta_t(_decimal_year(jd_utc)) / SECONDS_PER_DAY
    return jd_tt + tdb_minus_tt(jd_tt) / SECONDS_PER_DAY


def tdb_to_utc(jd_tdb: float) -> float:
    """Inverse of utc_to_tdb (fixed-point iteration; Delta-T changes slowly)."""
    jd = jd_tdb
    for _ in range(4):
        jd = jd - (utc_to_tdb(jd) - jd_tdb)
    return jd


def iso_to_jd_tdb(text: str) -> float:
    return utc_to_tdb(parse_utc(text))


def jd_tdb_to_iso(jd_tdb: float) -> str:
    return format_utc(tdb_to_utc(jd_tdb))
