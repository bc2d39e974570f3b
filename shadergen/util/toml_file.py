"""TOML inputs (pass manifests, scene files) read for checking, with errors at their line.

tomllib gives no positions for keys, so a problem with a key is reported at the
first line that sets it (`key = ...`, `[key]`, `[[key]]`), which is where a user
looks; a syntax error is reported where tomllib found it.
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path
from typing import Any

from shadergen.util.diagnostics import CompileError, Diagnostic
from shadergen.util.source import Location, SourceFile

_POSITION = re.compile(r"\s*\(at line (\d+), column (\d+)\)")


class TomlFile:
    def __init__(self, path: Path, what: str) -> None:
        self.path = path
        self.what = what  # "pass manifest", "scene file": how messages name the file
        self.file = SourceFile.read(path)

    def load(self) -> dict[str, Any]:
        try:
            return tomllib.loads(self.file.text)
        except tomllib.TOMLDecodeError as error:
            found = _POSITION.search(str(error))
            where = Location(self.file, int(found[1]), int(found[2])) if found \
                else self.at(None)
            message = _POSITION.sub("", str(error))
            raise CompileError(Diagnostic.error(f"invalid {self.what}: {message}",
                                                where)) from None

    def at(self, key: str | None, occurrence: int = 0) -> Location:
        """The line of `key` (its `occurrence`-th, counting from 0, e.g. in the n-th table)."""
        if key is not None:
            pattern = re.compile(rf"^\s*(\[\[?)?\s*{re.escape(key)}\b")
            for number, line in enumerate(self.file.text.splitlines(), start=1):
                if pattern.match(line):
                    if occurrence == 0:
                        return Location(self.file, number, len(line) - len(line.lstrip()) + 1)
                    occurrence -= 1
        return Location(self.file, 1, 1)

    def fail(self, message: str, key: str | None = None) -> CompileError:
        return CompileError(Diagnostic.error(message, self.at(key)))

    def check_keys(self, table: dict[str, Any], allowed: set[str], where: str) -> None:
        unknown = sorted(set(table) - allowed)
        if unknown:
            raise self.fail(f"unknown key '{unknown[0]}' in {where}; known keys: "
                            f"{', '.join(sorted(allowed))}", unknown[0])
