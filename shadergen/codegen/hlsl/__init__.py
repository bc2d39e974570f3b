"""The HLSL backend: the tree printed back as HLSL, with `#line` into the user's file."""
