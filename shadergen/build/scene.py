"""Scene manifests: build only the variants a scene draws.

A scene file (TOML) names the renderer, whether any light casts shadows, and the
objects: each a surface drawn with a mesh type.  The renderer decides the passes,
through a `Renderers` table the caller passes in: build/ sits below render/, so the
renderer registry (`shadergen.render.registry.RENDERERS`, which `shadergen build
--scene` passes) is handed down rather than imported.  There, the light pre-pass draws
opaque and alpha-tested surfaces with `gbuffer` and `material` and transparent ones
with `forward`; the forward renderer draws everything with `forward`; shadows add
`depth` for opaque and alpha-tested surfaces.  `passes` adds passes for every object,
whatever the renderer (a depth pre-pass, a user pass).  Paths are relative to the
scene file::

    renderer = "light-pre-pass"      # or "lpp", "forward": a registry name or alias
    shadows = true
    include_dirs = ["samples"]
    defines = { QUALITY = "2" }
    passes = []                      # extra passes for every object

    [[object]]
    surface = "samples/seed.surf.hlsl"
    mesh = "static"                  # static | skinned | instanced
    keywords = ["RIM_ON"]            # keywords of the surface's Keywords block it enables

Each object's surface is built with exactly the keyword combination it enables (each
set it does not name takes its first entry): only combinations the scene uses exist.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

from shadergen.util.toml_file import TomlFile

# One key set for both readers; `shadergen render` (render/scene_file.py) also reads
# camera, light, ambient, background, time and the drawing keys of each object.
SCENE_KEYS = {"renderer", "shadows", "include_dirs", "defines", "passes", "object",
              "camera", "light", "ambient", "background", "time", "ao"}
OBJECT_KEYS = {"surface", "mesh", "passes", "geometry", "position", "rotation", "scale",
               "constants", "textures", "instances", "bend", "keywords"}


class PassSelection(Protocol):
    """One renderer as a scene sees it (render/registry.py `RendererInfo` is one)."""

    name: str

    def passes_for(self, render_type: str, shadows: bool) -> list[str]:
        """The passes that draw a surface of `render_type`, in drawing order."""
        ...


class Renderers(Protocol):
    """The renderers a scene may name (render/registry.py `RENDERERS` is one)."""

    default: str  # the renderer of a scene file without `renderer`

    def names(self) -> tuple[str, ...]:
        """The renderers' own names, for messages (aliases not included)."""
        ...

    def lookup(self, name: str) -> PassSelection | None:
        """A renderer by name or alias; None when there is none."""
        ...


@dataclass
class SceneObject:
    surface: Path
    mesh: str
    passes: tuple[str, ...] = ()  # extra passes for this object
    keywords: tuple[str, ...] = ()  # keywords it enables (the surface's Keywords block)
    keywords_at: int = -1  # which `keywords = ...` line of the file is this object's


@dataclass
class Scene:
    path: Path
    renderer: PassSelection
    shadows: bool
    include_dirs: list[Path] = field(default_factory=list)
    defines: dict[str, str] = field(default_factory=dict)
    passes: tuple[str, ...] = ()
    objects: list[SceneObject] = field(default_factory=list)

    def passes_for(self, render_type: str, obj: SceneObject) -> list[str]:
        """The passes that draw `obj`, given its surface's render type."""
        wanted = self.renderer.passes_for(render_type, self.shadows)
        for extra in (*self.passes, *obj.passes):
            if extra not in wanted:
                wanted.append(extra)
        return wanted


def load_scene(path: Path, mesh_types: tuple[str, ...], renderers: Renderers) -> Scene:
    """Read and check a scene file; errors are diagnostics at the offending key's line.

    `renderers` resolves the `renderer` key (a name or an alias) to the renderer that
    selects each object's passes; Python callers pass `shadergen.render.registry.RENDERERS`
    (or their own table), as `shadergen build --scene` does.
    """
    toml = TomlFile(path, "scene file")
    fail = toml.fail
    data = toml.load()
    toml.check_keys(data, SCENE_KEYS, "the scene file")
    name = data.get("renderer", renderers.default)
    renderer = renderers.lookup(name) if isinstance(name, str) else None
    if renderer is None:
        raise fail(f"'renderer' must be one of: {', '.join(renderers.names())}", "renderer")
    shadows = data.get("shadows", False)
    if not isinstance(shadows, bool):
        raise fail("'shadows' must be true or false", "shadows")
    base = path.parent
    defines = data.get("defines", {})
    if not isinstance(defines, dict) or not all(isinstance(v, str | int)
                                                for v in defines.values()):
        raise fail("'defines' must be a table of NAME = \"value\"", "defines")
    scene = Scene(path, renderer, shadows,
                  [base / d for d in _strings(data, "include_dirs", fail)],
                  {k: str(v) for k, v in defines.items()},
                  tuple(_strings(data, "passes", fail)))
    objects = data.get("object", [])
    if not isinstance(objects, list) or not objects:
        raise fail("a scene needs at least one [[object]] with a surface and a mesh", "object")
    keyword_lines = 0
    for entry in objects:
        if not isinstance(entry, dict) or not {"surface", "mesh"} <= set(entry) or \
                set(entry) - OBJECT_KEYS:
            raise fail("each [[object]] has 'surface' and 'mesh' (and optionally 'passes' and "
                       "the keys `shadergen render` reads)", "object")
        if entry["mesh"] not in mesh_types:
            raise fail(f"unknown mesh type '{entry['mesh']}'; known: {', '.join(mesh_types)}",
                       "mesh")
        surface = base / entry["surface"]
        if not surface.is_file():
            raise fail(f"no such surface file: '{entry['surface']}'", "surface")
        keywords = tuple(_strings(entry, "keywords", fail))
        keyword_lines += "keywords" in entry
        scene.objects.append(SceneObject(surface, entry["mesh"],
                                         tuple(_strings(entry, "passes", fail)), keywords,
                                         keyword_lines - 1 if "keywords" in entry else -1))
    return scene


def _strings(data: dict, key: str, fail) -> list[str]:
    values = data.get(key, [])
    if not isinstance(values, list) or not all(isinstance(v, str) for v in values):
        raise fail(f"'{key}' must be a list of strings", key)
    return values


def surface_keywords(path: Path, include_dirs=(), defines=None):
    """The surface file's keyword sets (semantics/keywords.py); none when it declares no
    `Keywords` block (or a bad one, which the build reports itself)."""
    from shadergen.semantics.keywords import Keywords, declared_keywords

    try:
        return declared_keywords(path.read_text(encoding="utf-8", errors="replace"))
    except OSError:
        return Keywords()
