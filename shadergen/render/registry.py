"""Every reference renderer: its name, the passes it draws, its AOVs and its options.

Light on purpose (no numpy, no GL): `shadergen render`'s choices and `shadergen build
--scene`'s pass selection come from here, and neither should load a renderer to do so.
A renderer subpackage's `__init__.py` defines `RENDERER = RendererInfo(...)` and adding
one is adding its package to `PACKAGES`; its renderer class (`factory`, "module:Class")
is imported only when it draws.  `RENDERERS` is what the CLI passes to the build's scene
reader (build/scene.py `Renderers`: `names()`, `lookup()`, `default`).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

# The renderers shadergen ships, in the order `--help` lists them.
PACKAGES = ("shadergen.render.lpp", "shadergen.render.forward")


def int_range(low: int, high: int) -> Callable[[str], int]:
    """An option type: an integer from low to high (argparse reports anything else)."""
    def parse(text: str) -> int:
        value = int(text)
        if not low <= value <= high:
            raise ValueError(text)
        return value
    parse.__name__ = f"integer from {low} to {high}"
    return parse


@dataclass(frozen=True)
class RendererOption:
    """A renderer's own command-line option `--<name>`, handed to it as options[key]."""

    name: str            # "shadow-size"
    type: Callable[[str], Any]
    default: Any
    help: str

    @property
    def key(self) -> str:
        return self.name.replace("-", "_")


@dataclass(frozen=True)
class RendererInfo:
    """What the CLI and the build know of a renderer without loading it.

    `passes` maps each surface render type to the passes that draw a surface of that
    type, in drawing order; `shadow_pass` is added for the `shadow_casters` types when
    the scene has shadows.  `factory` is "module:Class" (or the class): called as
    `factory(scene, size, progress=..., options=...)`, it has `render() -> Frame`.
    """

    name: str
    summary: str
    passes: Mapping[str, tuple[str, ...]]
    aovs: tuple[str, ...]
    factory: str | Callable[..., Any]
    shadow_pass: str | None = None
    shadow_casters: tuple[str, ...] = ("opaque", "alphatest")
    aliases: tuple[str, ...] = ()
    options: tuple[RendererOption, ...] = field(default=())

    def passes_for(self, render_type: str, shadows: bool) -> list[str]:
        """The passes that draw a surface of `render_type` (build/scene.py PassSelection)."""
        wanted = list(self.passes.get(render_type, ()))
        if shadows and self.shadow_pass and render_type in self.shadow_casters and \
                self.shadow_pass not in wanted:
            wanted.append(self.shadow_pass)
        return wanted

    def all_passes(self, shadows: bool) -> list[str]:
        """Every pass the renderer may draw: what a frame generates for each surface."""
        out: list[str] = []
        for render_type in self.passes:
            out += [p for p in self.passes_for(render_type, shadows) if p not in out]
        return out

    def renderer_class(self) -> Callable[..., Any]:
        if not isinstance(self.factory, str):
            return self.factory
        module, _, name = self.factory.partition(":")
        return getattr(importlib.import_module(module), name)

    def create(self, scene: Any, size: tuple[int, int],
               progress: Callable[[str], None] | None = None,
               options: Mapping[str, Any] | None = None) -> Any:
        """The renderer for one scene, its options defaulted from the declarations."""
        given = dict(options or {})
        unknown = set(given) - {o.key for o in self.options}
        if unknown:
            raise ValueError(f"renderer '{self.name}' has no option(s) {sorted(unknown)}")
        values = {o.key: given.get(o.key, o.default) for o in self.options}
        return self.renderer_class()(scene, size, progress=progress, options=values)


class Registry:
    """The renderers by name and alias: the built-in packages plus any registered later."""

    default = "light-pre-pass"

    def __init__(self, packages: tuple[str, ...]) -> None:
        self._packages = packages
        self._loaded: list[RendererInfo] | None = None
        self._extra: list[RendererInfo] = []

    def all(self) -> list[RendererInfo]:
        if self._loaded is None:
            self._loaded = [importlib.import_module(p).RENDERER for p in self._packages]
        return [*self._loaded, *self._extra]

    def register(self, info: RendererInfo) -> None:
        """Add a renderer that is not one of PACKAGES (a plug-in, a test's toy)."""
        taken = {n for r in self.all() for n in (r.name, *r.aliases)}
        clash = taken & {info.name, *info.aliases}
        if clash:
            raise ValueError(f"renderer name(s) {sorted(clash)} already registered")
        self._extra.append(info)

    def unregister(self, name: str) -> None:
        self._extra = [r for r in self._extra if r.name != name]

    def names(self) -> tuple[str, ...]:
        """The renderers' own names, in registration order (aliases not included)."""
        return tuple(r.name for r in self.all())

    def lookup(self, name: str) -> RendererInfo | None:
        """A renderer by its name or an alias; None if there is none."""
        return next((r for r in self.all() if name == r.name or name in r.aliases), None)

    def get(self, name: str) -> RendererInfo:
        found = self.lookup(name)
        if found is None:
            raise KeyError(f"unknown renderer '{name}'; known: {', '.join(self.names())}")
        return found


RENDERERS = Registry(PACKAGES)
