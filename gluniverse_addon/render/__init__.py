"""Frames to files: what scripts/render.py runs, importable and testable without the command line.

arguments (flag types), scene_setup (build and configure the scene), frame_loop (render, encode, write),
srgb / png / exr / video (encoders), frame_files (atomic frame files), hud (the date overlay),
progress (per-frame lines), signals (Ctrl-C between steps), errors (exit codes).
Nothing here imports bpy, gpu or av at module level.
"""
