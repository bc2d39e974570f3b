"""The SPIR-V backend: glslang's SPIR-V of each generated HLSL stage, checked by spirv-val."""
