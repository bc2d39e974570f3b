"""Screen-space ambient occlusion: the "Angle based SSAO" article's method and better
variants, as HLSL full-screen passes, applied to the light pre-pass's ambient term."""
