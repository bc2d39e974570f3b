"""Placing a build's variants in OUT, one surface at a time, and the manifest last.

Identical programs are written once: in manifest order the first variant that has
a program owns its file, and the reflection of every other names that file.  A
file is written only when its content changes (stat data first).  A variant
placed before with the same owners for its programs keeps its recorded
reflection hash: nothing is decoded or encoded.  Each surface's records live in
its part of the build state (`state.py`), loaded when its turn comes (unless the
lookup loaded it already) and saved when it changed; the manifest is streamed by
`manifest.py`.  A surface whose files all stat as its stamp says (`state.py`) is not
placed at all: its programs' owners are registered again from the stamp, and its
manifest blocks are the last manifest's, unless sharing moved or its blocks moved.
Outputs of the last build that nothing produces now are removed just before the
manifest is renamed into place, and only then.
"""

from __future__ import annotations

import gc
import json
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from shadergen.build.manifest import ManifestWriter
from shadergen.build.state import BuildState, Stamp, SurfaceState
from shadergen.build.variant import BuiltVariant, Damaged, variant_order
from shadergen.codegen.targets import TARGETS
from shadergen.util.atomic import remove_stale_temporaries, write_atomically
from shadergen.util.diagnostics import Diagnostic
from shadergen.util.hashing import program_hash, text_hash
from shadergen.util.version import __version__


class Outcome(Protocol):
    """What placing reports into (the driver's BuildResult)."""

    diagnostics: list[Diagnostic]
    programs: dict[str, list[str]]
    written: int


@dataclass(slots=True)
class Placing:
    """One surface to place: how to get its variants given its part (None: its cache
    record is gone), its part when the lookup loaded it, its stamp when nothing of it
    changed."""

    name: str
    variants: Callable[[SurfaceState], list[BuiltVariant] | None]
    part: SurfaceState | None = None
    stamp: Stamp | None = None


def place(surfaces: Sequence[Placing], out: Path, manifest_path: Path,
          state: BuildState, result: Outcome, write_manifest: bool,
          cancelled: Callable[[], None]) -> bool:
    """Place every surface's variants (in manifest order) and, when `write_manifest`,
    the manifest; returns whether the manifest was written."""
    folder = os.path.abspath(out) + os.sep
    trusted = len(state.manifest) == 1 and state.index.matches(manifest_path, state.manifest[0])
    writer = ManifestWriter(manifest_path, __version__, state.surfaces if trusted else None)
    owners: dict[str, str] = {}
    stale: list[str] = []
    outputs: set[str] | None = None if trusted else set()  # to diff with an unknown manifest
    # unchanged surfaces in their places, all before them too: the owners of their programs
    # are as last time, registered only once a surface that is not comes (a no-op never)
    deferred: list[tuple[str, Stamp]] = []
    try:
        for surface in sorted(surfaces, key=lambda s: s.name + "/"):
            stamp = surface.stamp
            if stamp is not None and writer.in_order(surface.name, stamp.fingerprint):
                writer.again(surface.name, stamp.fingerprint)
                _count_shared(surface.name, stamp, result)
                deferred.append((surface.name, stamp))
                continue
            for name, earlier in deferred:
                for key, _, owner in earlier.programs(name):
                    owners.setdefault(key, owner)
            deferred = []
            if stamp is not None and writer.reusable(surface.name, stamp.fingerprint) and \
                    _replay(surface.name, stamp, owners, result):
                writer.again(surface.name, stamp.fingerprint)
                continue
            placed = _place_surface(surface, folder, out, owners, state, result, writer)
            if placed is None:
                write_manifest = False
                continue
            part, written = placed
            gc.collect(0)  # json's encoders leave reference cycles; the driver paused the
            # collector for its bookkeeping, so the young ones are collected per surface
            stale += sorted(part.wrote() - written)
            if outputs is not None:
                outputs |= written
        if not write_manifest:
            writer.discard()
            return False
        cancelled()  # Ctrl-C while placing: no manifest
        names = {record[0] for record in writer.records}
        gone = [record[0] for record in state.surfaces if record[0] not in names]
        if writer.unchanged():
            writer.discard()
            return False
        for surface in gone:
            stale += sorted(state.part(surface).wrote())
        if outputs is not None:
            stale += sorted(previous_outputs(manifest_path) - outputs)
        digest = writer.finish()
        for relative in stale:
            if ".." not in relative:
                (out / relative).unlink(missing_ok=True)
        writer.commit()
    except BaseException:
        writer.discard()
        raise
    state.forget(set(gone))
    state.index.remember(manifest_path, digest)
    state.manifest = [digest]
    state.surfaces = writer.records
    result.written += 1
    return True


def _count_shared(name: str, stamp: Stamp, result: Outcome) -> None:
    """The programs of an unchanged surface that another file owns, as placing it would
    count them (owners as last time)."""
    if any(stamp.owners):
        for key, own, owner in stamp.programs(name):
            if owner != own:
                result.programs.setdefault(key, [owner]).append(own)


def _replay(name: str, stamp: Stamp, owners: dict[str, str], result: Outcome) -> bool:
    """Register the owners of an unchanged surface's programs as placing it would; False
    (and nothing registered) when one of them is now owned by another file: sharing
    moved, the surface is placed."""
    added = []
    shared = []
    for key, own, chosen in stamp.programs(name):
        owner = owners.get(key)
        if owner is None:
            owner = owners[key] = own
            added.append(key)
        if owner != chosen:
            for key in added:
                del owners[key]
            return False
        if owner != own:
            shared.append((key, owner, own))
    for key, owner, own in shared:
        result.programs.setdefault(key, [owner]).append(own)
    return True


def _place_surface(surface: Placing, folder: str, out: Path,
                   owners: dict[str, str], state: BuildState, result: Outcome,
                   writer: ManifestWriter) -> tuple[SurfaceState, set[str]] | None:
    """One surface: its files written where they changed, its part renewed, its manifest
    block handed to the writer; None when a cache entry went bad under the build."""
    name = surface.name
    part = surface.part or state.part(name)
    surface.part = None
    variants = surface.variants(part)
    if variants is None:
        state.restamp(name, None)
        result.diagnostics.append(Diagnostic.error(
            f"the cache record of {name} went away during the build: run the build again"))
        return None
    for variant in variants:  # the part keeps its inputs' stat data fresh too
        for path in variant.inputs:
            part.index.file_hash(path)
    records: dict[str, dict] = {}
    entries: list[tuple[BuiltVariant, dict[str, str | None]]] = []
    written: set[str] = set()
    for variant in sorted(variants, key=lambda v: variant_order(v.surface, v.pass_name, v.mesh)):
        try:
            record, files, stages = _placement(variant, owners, part.placed.get(variant.key),
                                               result)
            # a program's owner is final once met in this order: write as we go, then let
            # the texts go (they are in the cache), so memory does not grow with the build
            for relative, (digest, text_of) in files.items():
                if not part.index.matches(folder + relative, digest):
                    path = out / relative
                    remove_stale_temporaries(path)  # a killed build's, writing this file
                    write_atomically(path, text_of())
                    part.index.remember(path, digest)
                    result.written += 1
        except Damaged:
            state.restamp(name, None)  # the next build looks it up through its part
            result.diagnostics.append(Diagnostic.error(
                f"the cache entry of {variant.surface} ({variant.pass_name}, {variant.mesh}) "
                "was damaged during the build; it is discarded: run the build again"))
            return None
        if variant.cache is not None:
            variant.files = None
        records[variant.key] = record
        written.update(files)
        entries.append((variant, stages))
    fingerprint = text_hash("\n".join(f"{key} {' '.join(record['owners'])}"
                                      for key, record in records.items()))
    writer.surface(name, fingerprint, lambda: [_entry(*e) for e in entries],
                   lambda: sorted(written))
    part.placed = records
    if variants and variants[0].request_key:
        part.record = [variants[0].request_key, variants[0].inputs,
                       [v.produced() for v in variants]]
    part.index.prune()
    part.save()
    request_key = variants[0].request_key if variants else ""
    state.restamp(name, part.stamp(
        name, request_key, fingerprint, sorted({f for v in variants for f in v.inputs}),
        sorted(written), folder, _programs_placed(records), len(variants))
        if request_key else None)
    return part, written


def _programs_placed(records: dict[str, dict]) -> Iterator[tuple[str, str, str]]:
    """The stamp's programs: key, own file and owner of each, in placement order."""
    for record in records.values():
        for program, owner in zip(record["programs"], record["owners"], strict=True):
            yield program[3], program[2], owner


def _entry(variant: BuiltVariant, stages: dict[str, str | None]) -> dict:
    """The variant's entry in the manifest."""
    return {"key": variant.key, "surface": variant.surface, "source": variant.source,
            "pass": variant.pass_name, "mesh": variant.mesh, "defines": variant.defines,
            "inputs": dict(sorted(variant.inputs.items())),
            "reflection": f"{variant.surface}/{variant.pass_name}.{variant.mesh}.json",
            **stages}


def _placement(variant: BuiltVariant, owners: dict[str, str], previous: dict | None,
               result: Outcome
               ) -> tuple[dict, dict[str, tuple[str, Callable[[], str | bytes]]],
                          dict[str, str | None]]:
    """One variant's placement record, the files it owns (hash, text) and its stages."""
    reflection_name = f"{variant.pass_name}.{variant.mesh}.json"
    programs = None
    if isinstance(previous, dict) and isinstance(previous.get("programs"), list) and \
            isinstance(previous.get("stages"), list):
        programs = previous["programs"]
        names = previous["stages"]
    if programs is None or not all(isinstance(p, list) and len(p) == 5 for p in programs):
        previous = None
        reflection = json.loads(variant.texts()[reflection_name])
        programs = [list(p) for p in _programs(reflection, variant.texts())]
        names = list(reflection["stages"])
    stages: dict[str, str | None] = dict.fromkeys(names)
    chosen = []
    files: dict[str, tuple[str, Callable[[], str | bytes]]] = {}
    for _, stage_name, own, key, digest in programs:
        owner = owners.setdefault(key, own)
        if owner != own:
            result.programs.setdefault(key, [owner]).append(own)
        chosen.append(owner)
        if owner == own:
            files[own] = (digest, lambda own=own: variant.texts()[own.split("/", 1)[1]])
        stages[stage_name] = stages.get(stage_name) or owner  # the manifest names HLSL first
    if previous is not None and previous.get("owners") == chosen and \
            isinstance(previous.get("reflection"), str):
        digest = previous["reflection"]
        files[f"{variant.surface}/{reflection_name}"] = (
            digest, lambda: _reflection(variant, reflection_name, programs, chosen))
    else:
        text = _reflection(variant, reflection_name, programs, chosen)
        digest = text_hash(text)
        files[f"{variant.surface}/{reflection_name}"] = (digest, lambda: text)
    record = {"programs": programs, "stages": names, "owners": chosen,
              "reflection": digest, "wrote": [[name, d] for name, (d, _) in files.items()]}
    return record, files, stages


def _stage_entries(reflection: dict) -> list[tuple[str, str, dict | None]]:
    """(language, stage, the reflection's entry for that shader), in TARGETS order."""
    return [(language, stage_name, entry) for language in TARGETS
            for stage_name, entry in TARGETS[language].stage_files(reflection).items()]


def _programs(reflection: dict, files: dict[str, str | bytes]
              ) -> list[tuple[str, str, str, str, str]]:
    """(language, stage, own file, program key, file hash) of each shader the variant has."""
    programs = []
    for language, stage_name, entry in _stage_entries(reflection):
        text = files.get(entry["file"].split("/", 1)[1]) if entry else None
        if text is None:  # no such stage, or its language was not asked for
            continue
        programs.append((language, stage_name, entry["file"], language + program_hash(text),
                         text_hash(text)))
    return programs


def _reflection(variant: BuiltVariant, reflection_name: str,
                programs: list[list[str]], chosen: list[str]) -> str:
    """The reflection as written: each shader named by the file that owns its program."""
    reflection = json.loads(variant.texts()[reflection_name])
    entries = {(language, stage): entry for language, stage, entry in _stage_entries(reflection)}
    for (language, stage_name, *_), owner in zip(programs, chosen, strict=True):
        entries[(language, stage_name)]["file"] = owner
    return json.dumps(reflection, indent=2) + "\n"


def previous_outputs(path: Path) -> set[str]:
    try:
        data = json.loads(path.read_text())
        return {f for f in data.get("files", []) if isinstance(f, str) and ".." not in f}
    except (OSError, ValueError, AttributeError):
        return set()


def same_text(path: Path, text: str) -> bool:
    try:
        return path.read_bytes() == text.encode("utf-8")
    except OSError:
        return False
