"""Pure Python + NumPy model of the solar system and the lighting parameters.

Nothing in this package imports bpy: it is tested without Blender.
"""
