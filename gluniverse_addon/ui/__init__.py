"""Thin Blender interface: panels, operators, preferences and keymaps that call build/draw."""
