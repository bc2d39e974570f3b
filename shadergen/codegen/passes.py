"""Render passes as data: a folder with a `pass.toml` manifest and Jinja templates.

A pass says what it needs from a surface (the `SUF_FUNC_OUTPUT` fields its frame
reads, the lighting function it calls), what it writes (render targets), which
pass-specific engine resources it makes available, and whether it needs a pixel
shader.  The generator reads only this description and the templates, so a user
adds a pass with `--template-dir DIR` (a folder holding `passes/<name>/`)
without touching Python.  The manifest format is documented in the README.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shadergen.codegen.emit import template_roots
from shadergen.codegen.stages import BY_NAME, pipeline_order
from shadergen.semantics.material_params import RENDER_TYPES
from shadergen.semantics.surface import (
    ENTRY_POINTS,
    SURFACE_OUTPUTS,
    VERTEX_INPUTS,
    pass_resources,
)
from shadergen.util.toml_file import TomlFile

MANIFEST = "pass.toml"
# Stages a pass may add between its vertex and pixel stages; their code is the pass's own
# template (no user function runs there, so liveness passes through them unchanged).
EXTRA_STAGES = ("geometry",)
PIXEL_SHADER_MODES = ("always", "side-effects")
LIGHT_FUNCTIONS = tuple(name for name in ENTRY_POINTS if name.startswith("lightFunc"))

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_-]*$")
_SEMANTIC = re.compile(r"^SV_(Target[0-7]|Depth)$")
_TARGET_TYPES = ("float", "float2", "float3", "float4", "uint", "uint2", "uint4", "int", "int4")


@dataclass(frozen=True)
class RenderTarget:
    """One pixel-shader output: `SV_Target0 float4 color`, or `SV_Depth`."""

    name: str
    semantic: str
    type: str

    def to_json(self) -> dict[str, str]:
        return {"name": self.name, "semantic": self.semantic, "type": self.type}


@dataclass(frozen=True)
class PassInterpolant:
    """An interpolant the pass's own stages carry besides the surface's: `source` names the
    vertex input the vertex frame copies into it; without one a later stage of the pass
    (its geometry template) writes it and the vertex frame zeroes it."""

    name: str
    type: str
    source: str | None = None


@dataclass(frozen=True)
class PassSpec:
    """A pass manifest, checked, with the template names the generator renders."""

    name: str
    folder: Path
    description: str
    render_types: tuple[str, ...]
    surface_outputs: tuple[str, ...]
    light_function: str | None
    default_lighting: Path | None
    offers: frozenset[str]
    uses: tuple[str, ...]
    targets: tuple[RenderTarget, ...]
    pixel_shader: str
    templates: dict[str, dict[str, str]]  # stage -> language -> template name
    vertex_inputs: tuple[str, ...] = ()   # VTX_FUNC_INPUT fields the frames read
    by_default: bool = True  # built when no pass is named (`default = false`: on request)
    interpolants: tuple[PassInterpolant, ...] = ()

    def applies_to(self, render_type: str) -> bool:
        return render_type in self.render_types

    @property
    def stages(self) -> tuple[str, ...]:
        """The pass's stages in pipeline order (the pixel stage may still be omitted)."""
        return tuple(s.name for s in pipeline_order(self.templates))

    def stage_templates(self, stage: str) -> dict[str, str]:
        """Language -> the template the stage is rendered from."""
        return self.templates[stage]


_KEYS = {
    "description": str, "render_types": list, "surface_outputs": list, "light_function": str,
    "default_lighting": str, "offers": list, "uses": list, "targets": list,
    "pixel_shader": str, "stages": list, "vertex_inputs": list, "interpolants": list,
    "default": bool,
}
_TARGET_KEYS = {"name", "semantic", "type"}
_INTERPOLANT_KEYS = {"name", "type", "from"}
_INTERPOLANT_TYPES = ("float", "float2", "float3", "float4", "uint", "int")
# Pass interpolants are named by the generator's reserved prefix, so no surface's collides.
_INTERPOLANT_NAME = re.compile(r"^shadergen[A-Z][A-Za-z0-9]*$")


class _Manifest(TomlFile):
    """Reads one manifest, reporting problems at the line of the key they concern."""

    def __init__(self, path: Path) -> None:
        super().__init__(path, "pass manifest")

    def load(self) -> dict[str, Any]:
        data = super().load()
        for key, value in data.items():
            if key not in _KEYS:
                known = ", ".join(sorted(_KEYS))
                raise self.fail(f"unknown key '{key}' in pass manifest; known keys: {known}",
                                key)
            if not isinstance(value, _KEYS[key]):
                raise self.fail(f"'{key}' must be a {_KEYS[key].__name__}", key)
        return data

    def names(self, data: dict[str, Any], key: str, allowed: Sequence[str] | None) -> tuple:
        values = data.get(key, [])
        for value in values:
            if not isinstance(value, str) or (allowed is not None and value not in allowed):
                choices = f"; expected one of: {', '.join(allowed)}" if allowed else ""
                raise self.fail(f"'{key}' has an invalid entry {value!r}{choices}", key)
        return tuple(values)


def load_pass(folder: Path, template_dirs: Sequence[Path] = ()) -> PassSpec:
    """The pass in `folder`; a bad manifest or a missing template raises CompileError.

    It offers the resources its own `resources.hlsli` declares, plus those of other
    passes that its manifest's `offers` names."""
    manifest = _Manifest(folder / MANIFEST)
    data = manifest.load()
    name = folder.name
    if not _NAME.match(name):
        raise manifest.fail(f"pass folder name '{name}' is not a valid pass name")
    light = data.get("light_function")
    if light is not None and light not in LIGHT_FUNCTIONS:
        raise manifest.fail(f"'light_function' must be one of: {', '.join(LIGHT_FUNCTIONS)}",
                            "light_function")
    default_lighting = None
    if "default_lighting" in data:
        if light is None:
            raise manifest.fail("'default_lighting' needs a 'light_function'", "default_lighting")
        default_lighting = folder / data["default_lighting"]
        if not default_lighting.is_file():
            raise manifest.fail(f"'default_lighting' file '{data['default_lighting']}' does "
                                "not exist in the pass folder", "default_lighting")
    resources = pass_resources(tuple(template_dirs))
    mode = data.get("pixel_shader", "always")
    if mode not in PIXEL_SHADER_MODES:
        raise manifest.fail(f"'pixel_shader' must be one of: {', '.join(PIXEL_SHADER_MODES)}",
                            "pixel_shader")
    targets = []
    for entry in data.get("targets", []):
        if not isinstance(entry, dict) or set(entry) != _TARGET_KEYS or \
                not all(isinstance(v, str) for v in entry.values()):
            raise manifest.fail("each [[targets]] entry needs exactly 'name', 'semantic' and "
                                "'type' (strings)", "targets")
        if not _SEMANTIC.match(entry["semantic"]):
            raise manifest.fail(f"render target semantic '{entry['semantic']}' must be "
                                "SV_Target0..7 or SV_Depth", "targets")
        if entry["type"] not in _TARGET_TYPES:
            raise manifest.fail(f"render target type '{entry['type']}' must be one of: "
                                f"{', '.join(_TARGET_TYPES)}", "targets")
        targets.append(RenderTarget(entry["name"], entry["semantic"], entry["type"]))
    if not targets and mode == "always":
        raise manifest.fail("a pass with no render targets must set "
                            "pixel_shader = \"side-effects\"", "pixel_shader")
    if not (folder / "ps.hlsl.j2").is_file():
        raise manifest.fail(f"pass '{name}' has no pixel-shader template 'ps.hlsl.j2'")
    if (folder / "vs.glsl.j2").is_file() and not (folder / "vs.hlsl.j2").is_file():
        raise manifest.fail(f"pass '{name}' has 'vs.glsl.j2' without 'vs.hlsl.j2' (HLSL is "
                            "always generated: the reflection describes its programs)")
    vertex_inputs = manifest.names(data, "vertex_inputs", tuple(VERTEX_INPUTS))
    interpolants = _interpolants(data, manifest, vertex_inputs)
    return PassSpec(
        name=name, folder=folder, description=data.get("description", ""),
        render_types=manifest.names(data, "render_types", RENDER_TYPES) or RENDER_TYPES,
        surface_outputs=manifest.names(data, "surface_outputs", tuple(SURFACE_OUTPUTS)),
        light_function=light, default_lighting=default_lighting,
        offers=_offers(manifest.names(data, "offers", sorted({*resources, *resources.values()})),
                       resources, name),
        uses=manifest.names(data, "uses", None), targets=tuple(targets), pixel_shader=mode,
        templates=_stage_templates(folder, name, manifest.names(data, "stages", EXTRA_STAGES)
                                   if "stages" in data else (), manifest),
        vertex_inputs=vertex_inputs, interpolants=interpolants,
        by_default=data.get("default", True))


def _offers(listed: tuple[str, ...], resources: dict[str, str], name: str) -> frozenset[str]:
    """The resource names the pass offers: its own, those listed, and every resource of a
    pass listed by name (`offers = ["material-lightmap"]`)."""
    owners = {*listed, name}
    return frozenset(listed) | {n for n, owner in resources.items() if owner in owners}


def _interpolants(data: dict[str, Any], manifest: _Manifest,
                  vertex_inputs: tuple[str, ...]) -> tuple[PassInterpolant, ...]:
    """The `[[interpolants]]` entries: `name` (shadergenX), `type`, optional `from` (one of
    the pass's `vertex_inputs`)."""
    found = []
    for entry in data.get("interpolants", []):
        if not isinstance(entry, dict) or not {"name", "type"} <= set(entry) <= \
                _INTERPOLANT_KEYS or not all(isinstance(v, str) for v in entry.values()):
            raise manifest.fail("each [[interpolants]] entry needs 'name' and 'type' and may "
                                "have 'from' (strings)", "interpolants")
        if not _INTERPOLANT_NAME.match(entry["name"]):
            raise manifest.fail(f"pass interpolant '{entry['name']}' must be named "
                                "shadergen<Name> (the generator's reserved prefix)",
                                "interpolants")
        if entry["type"] not in _INTERPOLANT_TYPES:
            raise manifest.fail(f"interpolant type '{entry['type']}' must be one of: "
                                f"{', '.join(_INTERPOLANT_TYPES)}", "interpolants")
        source = entry.get("from")
        if source is not None and source not in vertex_inputs:
            raise manifest.fail(f"interpolant '{entry['name']}' comes from '{source}', which "
                                "is not one of the pass's 'vertex_inputs'", "interpolants")
        found.append(PassInterpolant(entry["name"], entry["type"], source))
    return tuple(found)


def _stage_templates(folder: Path, name: str, extra: tuple[str, ...],
                     manifest: _Manifest) -> dict[str, dict[str, str]]:
    """Per stage and language: the pass's own `<suffix>.<language>.j2`, else the stage's
    frame.  The pixel template `ps.hlsl.j2` extends the context's `frame`, so it serves
    GLSL too unless the pass has a `ps.glsl.j2`; another stage's own HLSL template has
    no GLSL form unless its `.glsl.j2` twin exists (the GLSL backend says so).  An extra
    stage the manifest names (`stages = ["geometry"]`) has no frame: its HLSL template
    is required."""
    templates: dict[str, dict[str, str]] = {}
    for stage_name in extra:
        row = BY_NAME[stage_name]
        if not (folder / f"{row.suffix}.hlsl.j2").is_file():
            raise manifest.fail(f"pass '{name}' names the {stage_name} stage but has no "
                                f"'{row.suffix}.hlsl.j2' template", "stages")
        templates[stage_name] = {
            language: f"passes/{name}/{row.suffix}.{language}.j2" for language in row.frames
            if (folder / f"{row.suffix}.{language}.j2").is_file()}
    for row in (BY_NAME["vertex"], BY_NAME["pixel"]):
        own = {language: f"passes/{name}/{row.suffix}.{language}.j2" for language in row.frames
               if (folder / f"{row.suffix}.{language}.j2").is_file()}
        if row.name == "pixel":
            own.setdefault("glsl", own["hlsl"])
        templates[row.name] = own or dict(row.frames)
    return templates


def discover_passes(template_dirs: Sequence[Path] = (), on_request: bool = False
                    ) -> dict[str, PassSpec]:
    """Every pass under `<root>/passes/`, built-in ones first; a user pass may replace one.

    Passes whose manifest says `default = false` (voxelize, the lightmap passes) are left out unless
    `on_request`: they are built only when named (`--pass`, a renderer's pass list)."""
    found: dict[str, PassSpec] = {}
    for root in reversed(template_roots(template_dirs)):
        folder = root / "passes"
        if not folder.is_dir():
            continue
        for child in sorted(folder.iterdir()):
            if (child / MANIFEST).is_file():
                found[child.name] = load_pass(child, template_dirs)
    if not on_request:
        found = default_passes(found)
    return found


def default_passes(found: dict[str, PassSpec]) -> dict[str, PassSpec]:
    """The passes built when none is named: all but those whose manifest says
    `default = false` (voxelize: only a GI renderer or `--pass voxelize` asks for it)."""
    return {name: spec for name, spec in found.items() if spec.by_default}


BUILTIN_PASSES = ("gbuffer", "material", "forward", "depth")
