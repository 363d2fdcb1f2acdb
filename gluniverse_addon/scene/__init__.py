"""Scene building: turns the core model into Blender data (no bpy.ops, no UI context).

Public API: build_scene, frame_to_jd, jd_to_frame, body_objects, PRESETS.
"""
from .build import PRESETS, build_scene, frame_to_jd, jd_to_frame  # noqa: F401
from .ownership import body_objects  # noqa: F401
