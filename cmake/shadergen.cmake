# shadergen.cmake — build shadergen surface shaders as part of a CMake project.
#
# Usage:
#
#   cmake_minimum_required(VERSION 3.20)   # needed for DEPFILE, see below
#   project(game NONE)
#   include(path/to/shadergen/cmake/shadergen.cmake)
#
#   shadergen_add_shaders(<target>
#     OUTPUT_DIR <dir>                 # required; relative: to CMAKE_CURRENT_BINARY_DIR
#     [SURFACES <file>...]             # *.surf.hlsl; relative: to CMAKE_CURRENT_SOURCE_DIR
#     [SCENE <file.toml>]              # --scene; relative: to CMAKE_CURRENT_SOURCE_DIR
#     [PASSES <pass>...]               # --pass, each (default: every pass)
#     [MESHES <mesh>...]               # --mesh, each (default: every mesh type)
#     [INCLUDE_DIRS <dir>...]          # -I, each; relative: to CMAKE_CURRENT_SOURCE_DIR
#     [DEFINES <NAME=VAL>...]          # -D, each
#     [OPTIONS <arg>...]               # passed to `shadergen build` as they are
#     [PER_SURFACE])                   # one build node per surface, then a merge node
#
# At least one of SURFACES and SCENE is required.  The call adds a custom command that
# runs
#
#   shadergen build <surfaces> -o <dir> [--scene ...] [--pass ...] ... \
#       --depfile <dir>/shadergen.d -q
#
# and whose output is <dir>/shadergen-manifest.json, plus a target <target> (in ALL)
# that depends on it.  Other targets can depend on <target>, or on the manifest file
# itself (its full path is stored in the target property SHADERGEN_MANIFEST).
#
# PER_SURFACE (with SURFACES, not SCENE): instead, one custom command per surface S,
#
#   shadergen build S -o <dir> ... --manifest <dir>/.shadergen-parts/<name>.json \
#       --depfile <dir>/.shadergen-parts/<name>.d -q
#
# each with its own outputs and depfile, so the build system (and a distributed
# executor behind it) schedules, reruns and farms out surfaces independently; then
#
#   shadergen merge <parts...> -o <dir>/shadergen-manifest.json -q
#
# writes the manifest (only when it changes).  Programs are shared within a surface,
# not across surfaces, in this mode.
#
# Rebuilds: the command lists the surfaces and the scene as dependencies; everything
# else it reads (resolved #includes, pass templates, files named by the scene) comes
# from the depfile shadergen writes, so editing an included .hlsli reruns it and
# editing an unrelated file does not.  shadergen rewrites only the files whose contents
# changed, the manifest included.  Ninja handles that (CMake marks custom commands
# `restat`); with Makefiles, an edit that changes no output leaves the manifest older
# than that input, so the (quick, no-op) command runs again on later builds until some
# output does change.
#
# Which shadergen: the cache variable SHADERGEN_EXECUTABLE, found with
# find_program(shadergen) by default.  Set it on the command line to pick another one,
# for example -DSHADERGEN_EXECUTABLE=/path/to/venv/bin/shadergen; it may also be a
# list, e.g. "-DSHADERGEN_EXECUTABLE=python3;-m;shadergen".
#
# CMake version: DEPFILE in add_custom_command works with the Ninja generators since
# CMake 3.20 when policy CMP0116 is NEW (it is, under cmake_minimum_required(VERSION
# 3.20) or later); the Makefile generators support DEPFILE only from CMake 3.20 on;
# Visual Studio and Xcode need CMake 3.21.  Hence this module requires 3.20.

if(CMAKE_VERSION VERSION_LESS 3.20)
  message(FATAL_ERROR
    "shadergen.cmake needs CMake 3.20 or newer (add_custom_command DEPFILE support for "
    "the Ninja and Makefile generators); this is CMake ${CMAKE_VERSION}")
endif()

include_guard(GLOBAL)

# The includer's policy: without CMP0116 NEW, Ninja would read the depfile's paths
# unaltered, which only works by accident.
cmake_policy(GET CMP0116 _shadergen_cmp0116)
if(NOT _shadergen_cmp0116 STREQUAL "NEW")
  message(WARNING
    "shadergen.cmake: policy CMP0116 is not NEW here; use cmake_minimum_required(VERSION "
    "3.20) (or later) in the project so include dependencies are tracked correctly")
endif()
unset(_shadergen_cmp0116)

find_program(SHADERGEN_EXECUTABLE shadergen
  DOC "The shadergen command (a path, or a list such as python3;-m;shadergen)")

function(shadergen_add_shaders target)
  cmake_parse_arguments(PARSE_ARGV 1 arg
    "PER_SURFACE"
    "OUTPUT_DIR;SCENE"
    "SURFACES;PASSES;MESHES;INCLUDE_DIRS;DEFINES;OPTIONS")

  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR
      "shadergen_add_shaders(${target}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_OUTPUT_DIR)
    message(FATAL_ERROR "shadergen_add_shaders(${target}): OUTPUT_DIR is required")
  endif()
  if(NOT arg_SURFACES AND NOT arg_SCENE)
    message(FATAL_ERROR
      "shadergen_add_shaders(${target}): give SURFACES, a SCENE, or both")
  endif()
  if(arg_PER_SURFACE AND (arg_SCENE OR NOT arg_SURFACES))
    message(FATAL_ERROR
      "shadergen_add_shaders(${target}): PER_SURFACE needs SURFACES and no SCENE (a scene "
      "names its surfaces only when it is read)")
  endif()
  if(NOT SHADERGEN_EXECUTABLE)
    message(FATAL_ERROR
      "shadergen_add_shaders(${target}): the shadergen command was not found; install it "
      "(pip install shadergen) or set -DSHADERGEN_EXECUTABLE=/path/to/shadergen")
  endif()

  cmake_path(ABSOLUTE_PATH arg_OUTPUT_DIR BASE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
             NORMALIZE OUTPUT_VARIABLE out_dir)
  # Trailing slash from NORMALIZE on "dir/" would give "dir//shadergen-manifest.json".
  string(REGEX REPLACE "(.)/+$" "\\1" out_dir "${out_dir}")
  set(manifest "${out_dir}/shadergen-manifest.json")
  set(depfile "${out_dir}/shadergen.d")

  set(surfaces)
  foreach(surface IN LISTS arg_SURFACES)
    cmake_path(ABSOLUTE_PATH surface BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
               NORMALIZE)
    list(APPEND surfaces "${surface}")
  endforeach()
  set(common)
  foreach(pass IN LISTS arg_PASSES)
    list(APPEND common --pass "${pass}")
  endforeach()
  foreach(mesh IN LISTS arg_MESHES)
    list(APPEND common --mesh "${mesh}")
  endforeach()
  foreach(dir IN LISTS arg_INCLUDE_DIRS)
    cmake_path(ABSOLUTE_PATH dir BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE)
    list(APPEND common -I "${dir}")
  endforeach()
  foreach(define IN LISTS arg_DEFINES)
    list(APPEND common -D "${define}")
  endforeach()
  list(APPEND common ${arg_OPTIONS})

  if(arg_PER_SURFACE)
    set(parts)
    foreach(surface IN LISTS surfaces)
      # The output folder shadergen gives the surface (util/naming.py surface_name).
      cmake_path(GET surface FILENAME name)
      if(name MATCHES "\\.surf\\.hlsl$")
        string(REGEX REPLACE "\\.surf\\.hlsl$" "" name "${name}")
      elseif(name MATCHES "\\.hlsl$")
        string(REGEX REPLACE "\\.hlsl$" "" name "${name}")
      else()
        cmake_path(GET surface STEM LAST_ONLY name)
      endif()
      set(part "${out_dir}/.shadergen-parts/${name}.json")
      set(part_depfile "${out_dir}/.shadergen-parts/${name}.d")
      add_custom_command(
        OUTPUT "${part}"
        COMMAND ${SHADERGEN_EXECUTABLE} build "${surface}" -o "${out_dir}" ${common}
                --manifest "${part}" --depfile "${part_depfile}" -q
        DEPFILE "${part_depfile}"
        DEPENDS "${surface}"
        COMMENT "shadergen: building ${name} for ${target}"
        VERBATIM)
      list(APPEND parts "${part}")
    endforeach()
    add_custom_command(
      OUTPUT "${manifest}"
      COMMAND ${SHADERGEN_EXECUTABLE} merge ${parts} -o "${manifest}" -q
      DEPENDS ${parts}
      COMMENT "shadergen: merging the manifests of ${target} into ${manifest}"
      VERBATIM)
  else()
    set(args ${surfaces} -o "${out_dir}")
    set(depends ${surfaces})
    if(arg_SCENE)
      set(scene "${arg_SCENE}")
      cmake_path(ABSOLUTE_PATH scene BASE_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}" NORMALIZE)
      list(APPEND args --scene "${scene}")
      list(APPEND depends "${scene}")
    endif()
    list(APPEND args ${common} --depfile "${depfile}" -q)
    add_custom_command(
      OUTPUT "${manifest}"
      COMMAND ${SHADERGEN_EXECUTABLE} build ${args}
      DEPFILE "${depfile}"
      DEPENDS ${depends}
      COMMENT "shadergen: building shaders for ${target} into ${out_dir}"
      VERBATIM)
  endif()
  add_custom_target(${target} ALL DEPENDS "${manifest}")
  set_target_properties(${target} PROPERTIES
    SHADERGEN_MANIFEST "${manifest}"
    SHADERGEN_OUTPUT_DIR "${out_dir}")
endfunction()
