"""The add-on's GLSL run on arbitrary samples through Blender's gpu module, for the tests and benchmarks.

Unlike the rest of glsl_reference this package imports gluniverse_addon: it is the thing under test,
the GLSL the add-on draws with, evaluated one sample per pixel so it can be compared with the float64
references beside it.  Not part of the add-on or its extension zip.
- lighting.shade: shaders/lighting.glsl (glsl_reference.lighting.shade)
- shadows.covered_by, disc_covered, sunlight: shaders/shadows.glsl (glsl_reference.shadows)
- terms.ring_shade, atmosphere, limb, glare, ...: rings.glsl, atmosphere.glsl, limb.glsl
- harness.run_per_sample: the offscreen evaluation they share; the eval_*.glsl files beside it.
"""
