"""Test helpers shared by the suite: frames (GL vs ray-traced), engine frames, shared scenes, the extension smoke script
(DE421 and the lighting cases live in glsl_reference, which the benchmarks use too)."""
