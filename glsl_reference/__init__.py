"""Independent float64 NumPy references for GL-Universe.

Nothing here imports bpy, gpu, mathutils or gluniverse_addon: these modules are
written from the equations in docs/lighting.md, so that the GLSL path can be
checked against something that does not share its code.
"""
