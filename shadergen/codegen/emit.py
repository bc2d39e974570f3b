"""Rendering stage programs through the Jinja templates that hold their shape.

Templates are looked up in the user's `--template-dir` folders first, then in
shadergen's own `templates/`.  A template that fails to render is a template
bug, reported as `TemplateError` (an internal error, exit 3); the generated text
itself is checked by the validator, not here.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import os
import re
from collections.abc import Callable, MutableMapping, Sequence
from pathlib import Path
from typing import Any

import jinja2

from shadergen.codegen.hlsl.line_printer import GENERATED_MARKER, resolve_generated
from shadergen.util.atomic import write_atomically
from shadergen.util.resources import cache_folder, data_dir
from shadergen.util.version import __version__


def template_roots(template_dirs: Sequence[Path] = ()) -> list[Path]:
    """Where templates are looked up: the user's folders first, then the built-in ones."""
    return [*template_dirs, data_dir("templates")]


class TemplateError(Exception):
    """A template could not be loaded or rendered; the message names it and the line."""


Filters = tuple[tuple[str, Callable[..., Any]], ...]


_DICT_ATTRIBUTES = frozenset(dir(dict))


class _Environment(jinja2.Environment):
    """Jinja's environment, reading `d.key` of a plain dict as the item directly: Jinja
    tries the attribute first, and the exception every key raises was a third of a
    translation's render.  A dict's own attributes (`d.items`) still come first."""

    def __init__(self, **options: Any) -> None:
        super().__init__(**options)
        self._loaded: dict[tuple[str, str | None], jinja2.Template] = {}

    def get_template(self, name: str | jinja2.Template, parent: str | None = None,
                     globals: MutableMapping[str, Any] | None = None) -> jinja2.Template:
        """A template never reloaded (shadergen's own) from a plain dict of those loaded:
        Jinja's cache takes a lock and moves the entry in its queue at every lookup, two
        per stage render (the stage's template, then the base it extends).  Keyed as
        Jinja's cache is, by name and the template naming it (one entry per template and
        each template extending or including it, all the same Template object)."""
        if self.auto_reload or globals or not isinstance(name, str):
            return super().get_template(name, parent, globals)
        found = self._loaded.get((name, parent))
        if found is None:
            found = self._loaded[name, parent] = super().get_template(name, parent)
        return found

    def getattr(self, obj: Any, attribute: str) -> Any:
        if type(obj) is dict and attribute not in _DICT_ATTRIBUTES:
            try:
                return obj[attribute]
            except KeyError:
                pass
        return super().getattr(obj, attribute)

    def make_globals(self, d: MutableMapping[str, Any] | None) -> MutableMapping[str, Any]:
        """A template's globals as one plain dict of its own (the environment's, then its
        own over them).  Jinja's ChainMap follows later changes to the environment's
        globals, which shadergen never makes, but every render read it key by key (a
        KeyError from its first layer per global), twice: a sixth of a translation's
        render."""
        return {**self.globals, **(d or {})}


class _BytecodeCache(jinja2.BytecodeCache):
    """Compiled templates kept between processes in one folder: compiling a stage's
    template cost more than translating a small shader.

    Jinja checks an entry against its own bytecode format and the template's source (a
    checksum) and compiles again on a mismatch; the folder's name adds what else the code
    depends on (`_bytecode_folder`).  A file that cannot be read, decoded or written is
    passed over: the cache never fails a render.
    """

    def __init__(self, folder: Path) -> None:
        self.folder = folder

    def load_bytecode(self, bucket: jinja2.bccache.Bucket) -> None:
        try:
            data = (self.folder / f"{bucket.key}.jinja").read_bytes()
        except OSError:
            return
        try:
            bucket.bytecode_from_string(data)
        except Exception:  # a damaged entry (Jinja decodes its checksum unguarded)
            bucket.reset()

    def dump_bytecode(self, bucket: jinja2.bccache.Bucket) -> None:
        with contextlib.suppress(OSError):  # a read-only or full disk: compiled next time
            write_atomically(self.folder / f"{bucket.key}.jinja", bucket.bytecode_to_string())


# How every environment reads templates; the compiled code depends on these options.
_OPTIONS: dict[str, Any] = {"undefined": jinja2.StrictUndefined, "trim_blocks": True,
                            "lstrip_blocks": True, "keep_trailing_newline": True,
                            "autoescape": False}


def _bytecode_folder(filters: Filters) -> Path | None:
    """The user's cache folder for compiled templates, named by what the compiled code
    depends on beside the source, which Jinja's own check does not cover: Jinja's version,
    the environment's options and the backend's `filters` (which exist, and what each is
    passed: a `pass_context` filter is called with the context).  Jinja calls a filter on
    constant arguments while compiling and keeps the result in the code, so the name also
    covers shadergen's version and the files the filters are written in (size and time):
    an upgraded or edited filter never meets code compiled with the old one."""
    passed = sorted((name, str(getattr(function, "jinja_pass_arg", None)), _written(function))
                    for name, function in filters)
    key = hashlib.sha256(repr((jinja2.__version__, __version__, sorted(_OPTIONS.items()),
                               passed)).encode())
    return cache_folder(f"templates-{key.hexdigest()[:16]}")


def _written(function: Callable[..., Any]) -> tuple[str, int, int] | None:
    """The file `function` is written in, its size and modification time."""
    path = getattr(getattr(function, "__code__", None), "co_filename", None)
    try:
        found = os.stat(path) if path else None
    except OSError:
        found = None
    return (path, found.st_size, found.st_mtime_ns) if found else None


@functools.lru_cache(maxsize=8)
def environment(template_dirs: tuple[Path, ...] = (), filters: Filters = ()
                ) -> jinja2.Environment:
    """One Jinja environment per template search path and backend (its `filters`).
    shadergen's own templates are compiled once per process, unchecked after (they are
    part of the installed program), and their compiled code is kept in the user's cache
    folder; with a user's folders every use checks whether a template changed on disk, as
    Jinja does by default, and nothing is cached."""
    loader = jinja2.FileSystemLoader([str(p) for p in template_roots(template_dirs)])
    folder = None if template_dirs else _bytecode_folder(filters)
    env = _Environment(loader=loader, auto_reload=bool(template_dirs),
                       bytecode_cache=_BytecodeCache(folder) if folder else None, **_OPTIONS)
    env.filters.update(dict(filters))
    return env


def render(template: str, context: dict[str, Any], generated_name: str,
           template_dirs: Sequence[Path] = (), filters: Filters = ()) -> str:
    """The stage's text: the template rendered, `#line` markers resolved, blank runs folded."""
    env = environment(tuple(template_dirs), filters)
    try:
        text = env.get_template(template).render(context)
    except jinja2.TemplateSyntaxError as error:
        raise TemplateError(f"{error.filename or error.name}:{error.lineno}: template "
                            f"syntax error: {error.message}") from None
    except jinja2.TemplateError as error:
        raise TemplateError(f"template '{template}' failed: {error}") from None
    text = _folded(text)
    if GENERATED_MARKER not in text:  # only the surface printer's chunks have markers
        return text
    return resolve_generated(text, generated_name)


_TRAILING_BLANKS = re.compile(r"[ \t]+\n")
_BLANK_RUN = re.compile(r"\n\n\n+")  # a literal prefix: the engine searches for it quickly


def _folded(text: str) -> str:
    """`text` without trailing blanks, each run of blank lines folded to one, one final
    newline.  Substring searches first: a regular expression scanning every character
    of the program was a third of a small program's render."""
    if " \n" in text or "\t\n" in text:
        text = _TRAILING_BLANKS.sub("\n", text)
    if "\n\n\n" in text:
        text = _BLANK_RUN.sub("\n\n", text)
    return text.strip("\n") + "\n"
