"""`shadergen merge`: one manifest for OUT from the part manifests of per-surface builds.

A build system that gives each surface its own node runs
`shadergen build S -o OUT --manifest PART` per surface (each part locks only its
own manifest, so parts build in parallel) and then this step.  The merged
manifest lists every part's variants in the order one build would, and the union
of their files; two parts claiming one variant or one file are an error.  Files
the previous merged manifest listed that no part lists now (a surface dropped
from the build) are removed.  Entries are copied as text from the parts (each
checked to parse to its entry), not re-encoded: the merge costs reading the parts.
The manifest is written only when it changes, so a build system with `restat`
stops there.  Programs are shared within a part,
not across parts: that is the price of independent nodes.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from shadergen.build.manifest import MANIFEST_FORMAT, compose, entry_block, entry_texts
from shadergen.build.place import previous_outputs, same_text
from shadergen.build.variant import variant_order
from shadergen.util.atomic import write_atomically
from shadergen.util.diagnostics import Diagnostic


def merge(parts: Sequence[Path], target: Path) -> tuple[list[Diagnostic], bool]:
    """Merge the parts into `target` (OUT is its folder); (errors, whether it was written)."""
    out = target.parent
    errors: list[Diagnostic] = []
    variants: dict[tuple[str, str, str], tuple[str, Path]] = {}
    files: dict[str, Path] = {}
    versions: set[str] = set()
    for part in parts:
        read = _read(part, errors)
        if read is None:
            continue
        data, text = read
        versions.add(str(data.get("shadergen")))
        texts = entry_texts(text, data["variants"]) or [
            entry_block([v]).decode() for v in data["variants"]]
        for variant, entry in zip(data["variants"], texts, strict=True):
            which = (variant["surface"], variant["pass"], variant["mesh"])
            if which in variants:
                errors.append(Diagnostic.error(
                    f"{part}: variant {'/'.join(which)} is also in {variants[which][1]}"))
            variants[which] = (entry, part)
        for name in data["files"]:
            if name in files and files[name] != part:
                errors.append(Diagnostic.error(f"{part}: {name} is also in {files[name]}"))
            elif not (out / name).is_file():
                errors.append(Diagnostic.error(
                    f"{part}: lists {name}, which is not in {out} (build each part with "
                    f"-o {out})"))
            files[name] = part
    if len(versions) > 1:
        errors.append(Diagnostic.error(
            f"the parts come from different shadergen versions: {', '.join(sorted(versions))}"))
    if errors:
        return errors, False
    ordered = [variants[k][0] for k in sorted(variants, key=lambda k: variant_order(*k))]
    text = compose(versions.pop() if versions else "", ordered, sorted(files))
    if same_text(target, text):
        return [], False
    for name in sorted(previous_outputs(target) - set(files)):
        (out / name).unlink(missing_ok=True)
    write_atomically(target, text)
    return [], True


def _read(part: Path, errors: list[Diagnostic]) -> tuple[dict, str] | None:
    try:
        text = part.read_text(encoding="utf-8")
        data = json.loads(text)
    except OSError as error:
        errors.append(Diagnostic.error(f"cannot read part manifest '{part}': {error.strerror}"))
        return None
    except ValueError as error:
        errors.append(Diagnostic.error(f"{part}: not JSON: {error}"))
        return None
    if not isinstance(data, dict) or data.get("format") != MANIFEST_FORMAT or \
            not isinstance(data.get("variants"), list) or \
            not isinstance(data.get("files"), list) or \
            not all(isinstance(v, dict) and {"surface", "pass", "mesh"} <= set(v)
                    for v in data["variants"]):
        errors.append(Diagnostic.error(f"{part}: not a {MANIFEST_FORMAT} manifest"))
        return None
    return data, text
