"""The variants a frame needs: each object's passes, as its renderer declares them.

Each (surface, mesh) is generated once, with every pass the renderer may draw (the
generator leaves out passes that do not apply to the surface's render type); each
object then keeps the passes the registry gives for its render type
(`RendererInfo.passes_for`), the shadow pass only when a light casts shadows.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shadergen.render.core.scene_file import RenderScene, SceneObject
from shadergen.render.registry import RendererInfo


@dataclass
class FrameVariants:
    """(object key, pass) -> variant, and each object's render type."""

    variants: dict[tuple[str, str], Any] = field(default_factory=dict)
    render_types: dict[str, str] = field(default_factory=dict)

    def get(self, obj: SceneObject, pass_name: str) -> Any | None:
        return self.variants.get((obj.key, pass_name))

    def render_type(self, obj: SceneObject) -> str | None:
        """The surface's RenderType; None when no pass of the renderer draws it."""
        return self.render_types.get(obj.key)


def scene_shadows(scene: RenderScene) -> bool:
    return any(light.shadow for light in scene.lights)


def object_keywords(scene: RenderScene, obj: SceneObject) -> tuple[str, ...]:
    """The keyword combination `obj` enables; an unknown keyword is a scene error."""
    from shadergen.build.scene import surface_keywords
    from shadergen.semantics.keywords import KeywordError
    from shadergen.util.diagnostics import CompileError, Diagnostic
    from shadergen.util.toml_file import TomlFile

    try:
        return surface_keywords(obj.surface, scene.include_dirs).resolve(obj.keywords)
    except KeywordError as error:
        raise CompileError(Diagnostic.error(
            f"{obj.key}: {error}", TomlFile(scene.path, "scene file").at(
                "keywords", obj.keywords_line))) from None


def frame_variants(scene: RenderScene, info: RendererInfo,
                   substitutes: dict[str, str] | None = None) -> FrameVariants:
    """Generate (GLSL too) what `info`'s renderer draws of `scene`; errors raise CompileError.

    `substitutes` maps a renderer pass to one that draws it instead (`material` ->
    `material-lightmap` with baked GI) where that pass applies to the surface; the
    variant is then found under the renderer's pass name."""
    from shadergen.build.driver import generate
    from shadergen.codegen.passes import discover_passes
    from shadergen.util.diagnostics import CompileError

    found = discover_passes(on_request=True)
    shadows = scene_shadows(scene)
    substitutes = substitutes or {}
    names = info.all_passes(shadows)
    specs = [found[p] for p in [*names, *(substitutes[n] for n in names if n in substitutes)]]
    instead = {new: old for old, new in substitutes.items()}
    out = FrameVariants()
    cache: dict[tuple[Path, str, tuple[str, ...]], list] = {}
    for obj in scene.objects:
        combination = object_keywords(scene, obj)
        key = (obj.surface, obj.mesh, combination)
        if key not in cache:
            variants, diagnostics = generate(obj.surface, specs, [obj.mesh], scene.include_dirs,
                                             targets=("hlsl", "glsl"), keywords=combination)
            errors = [d for d in diagnostics if d.severity.value == "error"]
            if errors:
                raise CompileError(errors)
            cache[key] = variants
        if not cache[key]:
            continue
        render_type = cache[key][0].reflection["render_state"]["type"]
        out.render_types[obj.key] = render_type
        wanted = info.passes_for(render_type, shadows)
        for variant in cache[key]:
            if variant.pass_name in wanted:
                out.variants.setdefault((obj.key, variant.pass_name), variant)
            elif instead.get(variant.pass_name) in wanted:
                out.variants[(obj.key, instead[variant.pass_name])] = variant
    return out
