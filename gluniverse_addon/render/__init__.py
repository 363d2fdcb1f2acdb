"""Frames to files: what scripts/render.py runs, importable and testable without the command line.

arguments and checks (flag values, refused before anything is built), scene_setup (build and configure
the scene), frame_loop (render, overlay, encode, write, feed the movie), srgb / png / exr / video (the
encoders), frame_files (atomic frame files), join (a movie from frames on disk), hud (the date overlay
on pixels), progress (per-frame lines), signals (Ctrl-C between steps), errors (exit statuses).
Nothing here imports bpy, gpu or av at module level.
"""
