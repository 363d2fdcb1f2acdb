"""build_scene options: defaults, validation and everything derived from them (framing, key budget,
tessellation), with hard caps, all before any Blender data changes.  Every error names the option
and its allowed range.  No bpy here."""
import math

from . import bodies, classic, ephemeris, paths, scale, sphere, timescale
from .constants import CLASSIC_PRESETS, MAX_FRAME, PRESETS

DEFAULT_DATE = "2024-04-08T18:17:00Z"     # the total solar eclipse over North America
TEXTURE_SIZES = (1024, 2048, 4096, 8192)   # map widths; 2048 ships, others from make_textures.py
REFERENCE_HEIGHT_PX = 720                  # the 2016 window: 1280 x 720
SOLAR_FOV_DEG = 40.0
MAX_SEGMENTS, MAX_RINGS = 1024, 512
MAX_BUILD_VERTICES = 4_000_000             # about 1.4 GB of mesh and batch data
MIN_DAYS_PER_FRAME, MAX_DAYS_PER_FRAME = 1e-6, 3650.0
DEFAULT_FPS = 24
KNOWN = ("date", "epoch_frame", "days_per_frame", "frame_start", "frame_end", "scale", "focus", "segments",
         "rings", "tolerance_px", "textures", "texture_size", "fps", "orbit_curves")


def _int(name, value, lo, hi):
    if isinstance(value, bool) or not isinstance(value, int) and not (isinstance(value, float) and value.is_integer()):
        raise ValueError(f"{name}: must be a whole number in [{lo}, {hi}], got {value!r}")
    value = int(value)
    if not lo <= value <= hi:
        raise ValueError(f"{name}: must be in [{lo}, {hi}], got {value}")
    return value


def _float(name, value, lo, hi, *, open_low=False):
    rng = f"{'(' if open_low else '['}{lo}, {hi}]"
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number in {rng}, got {value!r}") from None
    if not math.isfinite(x) or x > hi or x < lo or (open_low and x == lo):
        raise ValueError(f"{name}: must be in {rng}, got {value!r}")
    return x


def validate(preset, options):
    """The complete, validated option set for a preset, with its derived framing (raises before
    anything is built)."""
    if preset not in PRESETS:
        raise ValueError(f"preset: must be one of {PRESETS}, got {preset!r}")
    unknown = sorted(set(options) - set(KNOWN))
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown option (known: {', '.join(KNOWN)})")
    is_classic = preset in CLASSIC_PRESETS
    o = dict(options)
    out = {"preset": preset}
    out["frame_start"] = _int("frame_start", o.get("frame_start", 1), 0, MAX_FRAME - 1)
    out["frame_end"] = _int("frame_end", o.get("frame_end", 250), out["frame_start"] + 1, MAX_FRAME)
    out["epoch_frame"] = _int("epoch_frame", o.get("epoch_frame", out["frame_start"]), -MAX_FRAME, MAX_FRAME)
    out["fps"] = _int("fps", o.get("fps", DEFAULT_FPS), 1, 240)
    if is_classic and o.get("date") is not None:
        raise ValueError(f"date: the {preset} preset is the 2016 scene and has no date")
    if is_classic and o.get("days_per_frame") is not None:
        raise ValueError(f"days_per_frame: the {preset} preset runs at the 2016 rates (real time per frame)")
    out["date"] = o.get("date") if o.get("date") is not None else DEFAULT_DATE
    out["jd_tdb"] = timescale.iso_to_jd_tdb(out["date"])
    if is_classic:
        out["days_per_frame"] = 1.0 / (out["fps"] * 86400.0)
    else:
        out["days_per_frame"] = _float("days_per_frame", o.get("days_per_frame", 1.0),
                                       MIN_DAYS_PER_FRAME, MAX_DAYS_PER_FRAME)
    default_scale = "classic" if is_classic else "compressed"
    out["scale"] = scale.check_mode(o.get("scale", default_scale))
    if is_classic and out["scale"] != "classic":
        raise ValueError(f"scale: the {preset} preset is the 2016 scene and supports only 'classic'")
    if not is_classic and out["scale"] == "classic":
        raise ValueError("scale: solar_system supports 'compressed' or 'true'")
    out["focus"] = bodies.canonical(o.get("focus", "Sun"), field="focus")
    if out["focus"] != "Sun" and out["scale"] != "true":
        raise ValueError("focus: a focus body other than the Sun needs scale='true'")
    out["segments"] = None if o.get("segments") is None else _int("segments", o["segments"], sphere.MIN_SEGMENTS,
                                                                  MAX_SEGMENTS)
    out["rings"] = None if o.get("rings") is None else _int("rings", o["rings"], sphere.MIN_RINGS, MAX_RINGS)
    out["tolerance_px"] = _float("tolerance_px", o.get("tolerance_px", 0.5), 0.0, 100.0, open_low=True)
    textures = o.get("textures", True)
    if not isinstance(textures, bool):
        raise ValueError(f"textures: must be True or False, got {textures!r}")
    out["textures"] = textures
    curves = o.get("orbit_curves", False)
    if not isinstance(curves, bool) or (curves and is_classic):
        raise ValueError(f"orbit_curves: True or False, and only for solar_system, got {curves!r} for {preset}")
    out["orbit_curves"] = curves
    size = o.get("texture_size", 2048)
    if size not in TEXTURE_SIZES:
        raise ValueError(f"texture_size: must be one of {TEXTURE_SIZES}, got {size!r}")
    out["texture_size"] = int(size)
    if not is_classic:
        lo, hi = ephemeris.TABLE2_RANGE
        first = min(out["frame_start"], out["epoch_frame"])
        last = max(out["frame_end"], out["epoch_frame"])
        jd_first = out["jd_tdb"] + (first - out["epoch_frame"]) * out["days_per_frame"]
        jd_last = out["jd_tdb"] + (last - out["epoch_frame"]) * out["days_per_frame"]
        if not (lo <= jd_first and jd_last <= hi):
            raise ValueError("date, days_per_frame, frame_end: the animation must stay within 3000 BC - 3000 AD")
    out.update(_classic_framing(out, preset) if is_classic else _solar_framing(out))
    _check_caps(out, n_bodies=8 if is_classic else len(bodies.BODY_NAMES) + 1)
    if not is_classic:
        out["path_values"] = paths.estimate_values(out)     # refuses hostile budgets and ranges, no arrays
    return out


def _tessellation(opts, max_radius_px):
    if opts["segments"]:
        seg = opts["segments"]
    else:
        needed = math.pi * math.sqrt(max(max_radius_px, 0.0) / opts["tolerance_px"])
        if needed > MAX_SEGMENTS:
            finest = max_radius_px * (math.pi / MAX_SEGMENTS) ** 2
            raise ValueError(f"tolerance_px: {opts['tolerance_px']:g} px needs {math.ceil(needed)} sphere segments; "
                             f"at most {MAX_SEGMENTS} (tolerance_px >= {finest:.3g} here, or give segments)")
        seg = sphere.segments_for(max_radius_px, opts["tolerance_px"])
    rings = opts["rings"] or max(sphere.MIN_RINGS, seg // 2)
    return min(seg, MAX_SEGMENTS), min(rings, MAX_RINGS)


def _classic_framing(o, preset):
    data = classic.load()
    cam_dist = data["scene"]["camera_location_gl"][2]
    fov = data["scene"]["camera_fov_deg"]
    px_per_unit = REFERENCE_HEIGHT_PX / 2 / (cam_dist * math.tan(math.radians(fov) / 2))
    seg, rings = _tessellation(o, max(c.radius for c in classic.scene(preset).values()) * px_per_unit)
    return {"segments": seg, "rings": rings, "key_budget": o["tolerance_px"] / px_per_unit}


def solar_camera(scale_mode, focus):
    """(extent, cam_dist) of the solar_system default camera in scene units."""
    if scale_mode != "true":
        extent = scale.heliocentric([49.0 * scale.AU_KM, 0.0, 0.0], scale_mode)[0]
        return extent, extent / math.tan(math.radians(SOLAR_FOV_DEG) / 2)
    extent = 8.0 * bodies.get(focus).radius_equatorial_km / scale.TRUE_KM_PER_UNIT
    return extent, extent


def _solar_framing(o):
    extent, cam_dist = solar_camera(o["scale"], o["focus"])
    units_per_px = 2 * cam_dist * math.tan(math.radians(SOLAR_FOV_DEG) / 2) / REFERENCE_HEIGHT_PX
    radii = {n: scale.radius(bodies.get(n).radius_equatorial_km, o["scale"]) for n in bodies.BODY_NAMES}
    # The largest body on screen at the default camera: the Sun (compressed) or the focus (true).
    on_screen = radii[o["focus"]] if o["scale"] == "true" else max(radii.values())
    seg, rings = _tessellation(o, on_screen / units_per_px)
    budget = o["tolerance_px"] * units_per_px
    out = {"segments": seg, "rings": rings, "key_budget": budget, "extent": extent, "cam_dist": cam_dist,
           "fov_deg": SOLAR_FOV_DEG}
    return out


def _check_caps(o, n_bodies):
    vertices = (o["segments"] + 1) * (o["rings"] + 1) * n_bodies
    if vertices > MAX_BUILD_VERTICES:
        raise ValueError(f"segments: {o['segments']} x {o['rings']} spheres for {n_bodies} bodies make {vertices:,} "
                         f"vertices; at most {MAX_BUILD_VERTICES:,} (lower segments/rings or raise tolerance_px)")
