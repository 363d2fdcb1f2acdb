"""A projection name onto a Blender camera's fields, the ones Cycles and GL_UNIVERSE both read.

set_projection(camera, projection, fov=180, tilt=0) sets Camera.type and the panorama fields:
- "perspective": type 'PERSP' (the lens as it is);
- "fisheye": 'PANO', FISHEYE_EQUIDISTANT, fisheye_fov = fov (a dome master at 180 degrees);
- "equisolid": 'PANO', FISHEYE_EQUISOLID, fisheye_fov = fov, fisheye_lens so that the fov's circle is the
  circle inscribed in the image's sensor (2 lens sin(fov / 4) = half the shorter sensor side);
- "equirect": 'PANO', EQUIRECTANGULAR over the whole sphere (longitude -180..180, latitude -90..90).
tilt (degrees) pitches the camera up about its own x axis: what it was aimed at then sits `tilt` degrees
below the image centre, towards the bottom edge, where a dome's front is (a dome master's centre is the
dome's zenith).  A camera whose rotation keys, drivers or constraints set is refused a tilt.
"""
from __future__ import annotations

import math

from ..core.panorama import PANORAMA_TYPES, PROJECTIONS, sensor_fit
FOV_RANGE = (10.0, 360.0)                 # Camera.fisheye_fov starts at 10 degrees
TILT_RANGE = (-90.0, 90.0)


def check(projection, fov, tilt):
    """ValueError naming the field and its range, before anything changes."""
    if projection not in PROJECTIONS:
        raise ValueError(f"projection: must be one of {', '.join(PROJECTIONS)}, got {projection!r}")
    if not (isinstance(fov, (int, float)) and FOV_RANGE[0] <= fov <= FOV_RANGE[1]):
        raise ValueError(f"fov: must be within [{FOV_RANGE[0]:g}, {FOV_RANGE[1]:g}] degrees, got {fov!r}")
    if projection == "equisolid" and fov >= 360.0:
        raise ValueError(f"fov: an equisolid fisheye must be under 360 degrees, got {fov!r}")
    if not (isinstance(tilt, (int, float)) and TILT_RANGE[0] <= tilt <= TILT_RANGE[1]):
        raise ValueError(f"tilt: must be within [{TILT_RANGE[0]:g}, {TILT_RANGE[1]:g}] degrees, got {tilt!r}")


def projection_of(cam_data):
    """The PROJECTIONS name of a camera's fields ('perspective' for PERSP and ORTHO; None for a panorama
    type that has no name here)."""
    if cam_data.type != "PANO":
        return "perspective"
    return next((name for name, kind in PANORAMA_TYPES.items() if kind == cam_data.panorama_type), None)


def set_projection(camera, projection, *, fov=180.0, tilt=0.0, resolution=None):
    """Set camera (a camera Object) to `projection` (PROJECTIONS) with a fisheye fov (degrees) and a dome
    tilt (degrees, the camera pitched up about its own x axis); resolution (width, height) fits the
    equisolid circle to the image (default: the scene render size is not known here, so square)."""
    check(projection, fov, tilt)
    if tilt and _rotation_driven(camera):
        raise ValueError("tilt: the camera's rotation is animated or constrained, which would undo the tilt "
                         "(tilt it in its keys, or parent it to a tilted empty)")
    data = camera.data
    if projection == "perspective":
        data.type = "PERSP"
    else:
        data.type = "PANO"
        data.panorama_type = PANORAMA_TYPES[projection]
        if projection == "equirect":
            data.latitude_min, data.latitude_max = -math.pi / 2, math.pi / 2
            data.longitude_min, data.longitude_max = -math.pi, math.pi
        else:
            data.fisheye_fov = math.radians(fov)
        if projection == "equisolid":
            w, h = resolution or (1, 1)
            sensor = sensor_fit(data.sensor_width, data.sensor_height, data.sensor_fit, w, h)
            lens = min(sensor) / (4.0 * math.sin(math.radians(fov) / 4.0))
            limit = data.bl_rna.properties["fisheye_lens"].hard_max
            if lens > limit:
                raise ValueError(f"fov: an equisolid fisheye this narrow needs a {lens:.0f} mm lens, over "
                                 f"Blender's {limit:g} mm (use 'fisheye' or a wider fov)")
            data.fisheye_lens = lens
    if tilt:
        from mathutils import Matrix
        camera.matrix_basis = camera.matrix_basis @ Matrix.Rotation(math.radians(tilt), 4, "X")


def _rotation_driven(ob):
    """True when keys, drivers or constraints set the object's rotation (a tilt made once would not last)."""
    if any(c.type in _AIMING and not c.mute for c in ob.constraints):
        return True
    anim = ob.animation_data
    if anim is None:
        return False
    curves = list(anim.drivers)
    action = anim.action
    if action is not None:
        if hasattr(action, "fcurves"):                   # Blender 4.2-4.3
            curves += list(action.fcurves)
        else:                                           # 4.4+: the slot's channelbag
            from bpy_extras import anim_utils
            bag = anim_utils.action_get_channelbag_for_slot(action, anim.action_slot)
            curves += list(bag.fcurves) if bag is not None else []
    return any(fc.data_path.startswith("rotation") for fc in curves)


_AIMING = {"TRACK_TO", "DAMPED_TRACK", "LOCKED_TRACK", "COPY_ROTATION", "CHILD_OF", "TRANSFORM", "COPY_TRANSFORMS",
           "LIMIT_ROTATION", "PIVOT", "ACTION"}
