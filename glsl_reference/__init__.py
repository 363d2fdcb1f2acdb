"""Independent float64 NumPy references for GL-Universe.

Nothing here imports bpy, gpu, mathutils or gluniverse_addon: these modules are
written from the equations in docs/lighting.md, so that the GLSL path can be
checked against something that does not share its code.  The exception is glsl_reference.gpu,
which runs the add-on's GLSL on samples (what these references are compared with).  lighting_cases
holds the lighting tests' inputs and tolerance law; de421 reads JPL DE421 (jplephem) for positions.
"""
