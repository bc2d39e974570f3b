"""Golden generated shaders stored once per distinct program, with an index of their variants.

A variant's shader files repeat across mesh types and surfaces (a pixel shader that
reads nothing mesh-specific is the same program for static, skinned and instanced).
So each shader file is stored as a *program file*,
`tests/golden/programs/<program hash>-<text hash>.<stage>.<language>`: the file's text
with the variant's own names replaced by placeholders -- `${source}`, `${pass}` and
`${mesh}` in the header comment, `${file}` in the `#line` that names the generated file
itself -- so variants that differ only there share one file.  The program hash
(`shadergen.util.hashing.program_hash`, the one the reflection's `stages.*.program`
reports) ignores comments and `#line`; the 6-digit hash of the stored text keeps two
texts of one program apart (e.g. `#line`s into different surfaces).

`tests/golden/generated/index.json` maps every variant's shader file
(`seed/forward.static.ps.hlsl`) to its program file.  Reflection JSON stays one file per
variant (`tests/golden/generated/<surface>/<pass>.<mesh>.json`): every reflection names
its variant and its mesh's attributes, so no two are equal and a content-hash store
would only rename them.

`pytest --update-golden` rewrites the index entries of the surfaces it generated,
writes their program files and deletes program files no index entry names.  A changed
program is a new program file; a failing check shows the unified diff of that one file.
"""

from __future__ import annotations

import difflib
import json
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from shadergen.codegen.program import Variant
from shadergen.util.hashing import program_hash, text_hash

PLACEHOLDERS = ("${source}", "${pass}", "${mesh}", "${file}")


def _substitutions(file: str, source: str, pass_name: str, mesh: str) -> list[tuple[str, str]]:
    """(text in the variant's file, text in the program file)."""
    return [(f"from {source}: pass '{pass_name}', mesh '{mesh}'",
             "from ${source}: pass '${pass}', mesh '${mesh}'"),
            (f'"{file}"', '"${file}"')]


def _names(path: str, reflection: dict) -> tuple[str, str, str, str]:
    """(file name, source, pass, mesh) of a variant file `<surface>/<pass>.<mesh>.<...>`."""
    variant = reflection["variant"]
    return Path(path).name, variant["source"], variant["pass"], variant["mesh"]


def to_program(text: str, names: tuple[str, str, str, str]) -> str:
    for actual, placeholder in _substitutions(*names):
        text = text.replace(actual, placeholder)
    return text


def from_program(text: str, names: tuple[str, str, str, str]) -> str:
    for actual, placeholder in _substitutions(*names):
        text = text.replace(placeholder, actual)
    return text


def program_file(path: str, text: str, names: tuple[str, str, str, str]) -> tuple[str, str]:
    """(program file name, its text) for the variant file `path` holding `text`."""
    stored = to_program(text, names)
    if from_program(stored, names) != text or any(p in text for p in PLACEHOLDERS):
        raise AssertionError(f"{path}: the text does not survive the placeholder round trip")
    suffix = ".".join(Path(path).name.split(".")[-2:])  # ps.hlsl
    return f"{program_hash(text)}-{text_hash(stored)[:6]}.{suffix}", stored


@dataclass
class ProgramStore:
    """The index and the program files under `golden` (tests/golden)."""

    golden: Path
    update: bool = False
    written: dict[str, str] = field(default_factory=dict)   # this session: file -> program
    texts: dict[str, str] = field(default_factory=dict)     # program file -> text
    surfaces: set[str] = field(default_factory=set)         # surfaces generated this session

    @property
    def programs(self) -> Path:
        return self.golden / "programs"

    @property
    def index_path(self) -> Path:
        return self.golden / "generated" / "index.json"

    def index(self) -> dict[str, str]:
        if not self.index_path.exists():
            return {}
        return json.loads(self.index_path.read_text(encoding="utf-8"))

    def text(self, path: str) -> str | None:
        """A variant file's golden text (`seed/forward.static.vs.glsl`), or None."""
        program = self.index().get(path)
        if program is None:
            return None
        reflection = json.loads((self.golden / "generated" /
                                 f"{path.split('.')[0]}.{path.split('.')[1]}.json")
                                .read_text(encoding="utf-8"))
        stored = (self.programs / program).read_text(encoding="utf-8")
        return from_program(stored, _names(path, reflection))

    def check_variants(self, surface: str, variants: list[Variant]) -> None:
        """Every shader file of one surface's variants against the store (or into it)."""
        index = self.index()
        self.surfaces.add(surface)
        produced = set()
        failures = []
        for variant in variants:
            for name, text in variant.files.items():
                if name.endswith(".json"):
                    continue
                path = f"{surface}/{name}"
                produced.add(path)
                names = _names(path, variant.reflection)
                program, stored = program_file(path, text, names)
                self.written[path] = program
                self.texts[program] = stored
                if self.update:
                    continue
                if path not in index:
                    failures.append(f"{path} is not in {self._relative(self.index_path)}: run "
                                    "pytest --update-golden and review it")
                elif index[path] != program or self._stored(index[path]) != stored:
                    failures.append(self._difference(path, index[path], stored))
        stale = sorted(p for p in index if p.split("/")[0] == surface and p not in produced)
        if stale and not self.update:
            failures.append(f"index entries no variant produces any more: {stale}")
        if failures:
            pytest.fail("\n".join(failures) + "\n(if intended: pytest --update-golden, then "
                        "review git diff)", pytrace=False)

    def _stored(self, program: str) -> str | None:
        path = self.programs / program
        return path.read_text(encoding="utf-8") if path.exists() else None

    def _difference(self, path: str, program: str, stored: str) -> str:
        expected = self._stored(program) or ""
        diff = "".join(difflib.unified_diff(
            expected.splitlines(keepends=True), stored.splitlines(keepends=True),
            fromfile=f"programs/{program} (golden)", tofile=f"{path} (now, as a program)",
            n=2))
        return f"{path} differs from its golden program:\n{diff}"

    def write(self) -> None:
        """After an --update-golden session: the index, new program files, no orphans."""
        if not self.update or not self.written:
            return
        index = {p: k for p, k in self.index().items() if p.split("/")[0] not in self.surfaces}
        index.update(self.written)
        self.programs.mkdir(parents=True, exist_ok=True)
        for program in set(index.values()):
            path = self.programs / program
            if program in self.texts and (not path.exists() or
                                          path.read_text(encoding="utf-8") != self.texts[program]):
                path.write_text(self.texts[program], encoding="utf-8")
        for path in self.programs.iterdir():
            if path.name not in set(index.values()):
                path.unlink()
        self.index_path.parent.mkdir(parents=True, exist_ok=True)
        self.index_path.write_text(json.dumps(dict(sorted(index.items())), indent=1) + "\n",
                                   encoding="utf-8")

    def _relative(self, path: Path) -> str:
        return path.relative_to(self.golden.parent.parent).as_posix()
