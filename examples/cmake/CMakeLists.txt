# Builds every sample surface with shadergen.  From the repository root:
#
#   cmake -S examples/cmake -B build/cmake-example -G Ninja
#   cmake --build build/cmake-example
#
# (add -DSHADERGEN_EXECUTABLE=/path/to/shadergen if `shadergen` is not on PATH).
# Shaders land in build/cmake-example/shaders/<surface>/; edit a sample or
# samples/include/surface_common.hlsli and build again to see only that rerun.
cmake_minimum_required(VERSION 3.20)
project(shadergen_example NONE)

include(${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/shadergen.cmake)

file(GLOB surfaces CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../../samples/*.surf.hlsl)

shadergen_add_shaders(sample_shaders
  OUTPUT_DIR shaders
  SURFACES ${surfaces}
  INCLUDE_DIRS ../../samples)
