"""The GLSL backend: the typed tree translated to GLSL 450 core."""
