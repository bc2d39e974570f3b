"""Voxel cone tracing global illumination for the light pre-pass (issue 16).

voxelize.py draws the generated `voxelize` pass into a voxel volume; pipeline.py injects
direct light, builds the mip-maps and traces cones with the HLSL compute shaders of
`shaders/` (programs.py translates them); measure.py compares the result with the
ray-traced one-bounce truth (render/truth/indirect.py).
"""
