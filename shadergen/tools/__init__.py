"""External compilers: finding and running glslang, spirv-val, spirv-opt, SPIRV-Cross, and
turning their messages into diagnostics."""
