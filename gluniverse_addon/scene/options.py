"""build_scene options: defaults and validation (every error names the option and its range)."""
import math

from ..core import bodies, ephemeris, scale, sphere, timescale

PRESETS = ("geocentric", "heliocentric", "solar_system")
DEFAULT_DATE = "2024-04-08T18:17:00Z"     # the total solar eclipse over North America
MAX_FRAME = 1_048_574                      # Blender's frame limit
TEXTURE_SIZES = (1024, 2048, 4096, 8192)   # map widths; 2048 ships, others from make_textures.py


def _int(name, value, lo, hi):
    if isinstance(value, bool) or not isinstance(value, int) and not (isinstance(value, float) and value.is_integer()):
        raise ValueError(f"{name}: must be a whole number in [{lo}, {hi}], got {value!r}")
    value = int(value)
    if not lo <= value <= hi:
        raise ValueError(f"{name}: must be in [{lo}, {hi}], got {value}")
    return value


def _float(name, value, lo, hi, *, open_low=False):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number in {'(' if open_low else '['}{lo}, {hi}], got {value!r}") from None
    if not math.isfinite(x) or x > hi or x < lo or (open_low and x == lo):
        raise ValueError(f"{name}: must be in {'(' if open_low else '['}{lo}, {hi}], got {value!r}")
    return x


def validate(preset, options):
    """The complete, validated option set for a preset (raises before anything is built)."""
    if preset not in PRESETS:
        raise ValueError(f"preset: must be one of {PRESETS}, got {preset!r}")
    known = {"date", "days_per_frame", "frame_start", "frame_end", "scale", "focus", "segments",
             "rings", "tolerance_px", "textures", "texture_size", "fps"}
    unknown = sorted(set(options) - known)
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown option (known: {', '.join(sorted(known))})")
    classic = preset != "solar_system"
    o = dict(options)
    out = {"preset": preset}
    out["date"] = o.get("date", DEFAULT_DATE)
    out["jd_tdb"] = timescale.iso_to_jd_tdb(out["date"])
    out["days_per_frame"] = _float("days_per_frame", o.get("days_per_frame", 1.0), 0.0, 3650.0, open_low=True)
    out["frame_start"] = _int("frame_start", o.get("frame_start", 1), 0, MAX_FRAME - 1)
    out["frame_end"] = _int("frame_end", o.get("frame_end", 250), out["frame_start"] + 1, MAX_FRAME)
    out["fps"] = _int("fps", o.get("fps", 24), 1, 240)
    default_scale = "classic" if classic else "compressed"
    out["scale"] = scale.check_mode(o.get("scale", default_scale))
    if classic and out["scale"] != "classic":
        raise ValueError(f"scale: the {preset} preset is the 2016 scene and supports only 'classic'")
    if not classic and out["scale"] == "classic":
        raise ValueError("scale: solar_system supports 'compressed' or 'true'")
    out["focus"] = o.get("focus", "Sun")
    if out["focus"] not in bodies.BODY_NAMES:
        raise ValueError(f"focus: must be one of {bodies.BODY_NAMES}, got {out['focus']!r}")
    if out["focus"] != "Sun" and out["scale"] != "true":
        raise ValueError("focus: a focus body other than the Sun needs scale='true'")
    out["segments"] = None if o.get("segments") is None else _int("segments", o["segments"], sphere.MIN_SEGMENTS, 1024)
    out["rings"] = None if o.get("rings") is None else _int("rings", o["rings"], sphere.MIN_RINGS, 512)
    out["tolerance_px"] = _float("tolerance_px", o.get("tolerance_px", 0.5), 0.0, 100.0, open_low=True)
    textures = o.get("textures", True)
    if not isinstance(textures, bool):
        raise ValueError(f"textures: must be True or False, got {textures!r}")
    out["textures"] = textures
    size = o.get("texture_size", 2048)
    if size not in TEXTURE_SIZES:
        raise ValueError(f"texture_size: must be one of {TEXTURE_SIZES}, got {size!r}")
    out["texture_size"] = int(size)
    last_jd = out["jd_tdb"] + (out["frame_end"] - out["frame_start"]) * out["days_per_frame"]
    lo, hi = ephemeris.TABLE2_RANGE
    if not classic and not (lo <= out["jd_tdb"] and last_jd <= hi):
        raise ValueError("date, days_per_frame, frame_end: the animation must stay within 3000 BC - 3000 AD")
    return out
