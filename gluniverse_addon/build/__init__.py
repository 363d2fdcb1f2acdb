"""Scene building: turns the core model into Blender data (no bpy.ops, no UI context)."""
from .scene import PRESETS, build_scene, frame_to_jd  # noqa: F401
