"""Generated shaders and rendered images compared with reviewed files beside the test.

A test's golden folder is `<test dir>/golden/<module>/<test>/`: one sub-folder of
generated files per `build` call (named after the surface), one PNG (or, for linear
data, EXR) per `render` call.  Without `--update-golden` a difference fails the test
with a unified diff (or the image metric); with it the files are written, and the
reviewer reads the diff.
"""

from __future__ import annotations

import contextlib
import difflib
import os
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import pytest


@dataclass(frozen=True)
class Tolerance:
    """How far a rendered image may be from its golden image, in 8-bit sRGB levels
    (0-255) of the tone-mapped AOV: the largest difference of any channel of any
    pixel, and the mean over all channels and pixels."""

    max_levels: int = 3
    mean_levels: float = 1.0


@dataclass(frozen=True)
class HdrTolerance:
    """How far an AOV's linear float data (as `-o x.exr` writes it) may be from its
    golden: the root-mean-square of the difference over that of the golden data, so one
    number serves colour, normals and depth in scene units alike."""

    relative_rmse: float = 1e-3


class ShaderGolden:
    """What a test calls: `build` and `render`, each checked against its golden files."""

    def __init__(self, folder: Path, base: Path, update: bool, scratch: Path) -> None:
        self.folder = folder    # <test dir>/golden/<module>/<test>
        self.base = base        # the test file's folder: relative paths start here
        self.update = update
        self.scratch = scratch  # where a failing render leaves its image
        self.used: set[str] = set()

    # ------------------------------------------------------------ shaders

    def build(self, surface: str | os.PathLike, passes: Sequence[str] | None = None,
              meshes: Sequence[str] | None = None, targets: Sequence[str] = ("hlsl",),
              include_dirs: Sequence[str | os.PathLike] = (),
              defines: Mapping[str, str] | None = None,
              template_dirs: Sequence[str | os.PathLike] = (),
              name: str | None = None) -> dict[str, str]:
        """Generate every (pass, mesh) variant of `surface` and compare each file (shaders
        of `targets`, reflection JSON) with `golden/.../<name>/`; returns the files.
        Paths are relative to the test file's folder; `name` defaults to the surface's."""
        from shadergen.codegen.targets import TARGETS
        from shadergen.util.naming import surface_name

        unknown = [t for t in targets if t not in TARGETS]
        if unknown:
            pytest.fail(f"shader_golden.build: unknown target '{unknown[0]}'; known: "
                        f"{', '.join(TARGETS)}", pytrace=False)
        files = self._generate(Path(surface), passes, meshes, tuple(targets), include_dirs,
                               dict(defines or {}), template_dirs)
        self._compare_folder(self._claim(name or surface_name(surface)), files)
        return files

    def _generate(self, surface: Path, passes, meshes, targets: tuple[str, ...], include_dirs,
                  defines: dict[str, str], template_dirs) -> dict[str, str]:
        from shadergen.build.driver import generate
        from shadergen.codegen.mesh_types import MESH_TYPES
        from shadergen.codegen.passes import default_passes, discover_passes
        from shadergen.util.diagnostics import render_text

        # generated code names the surface by the path it was given: relative to the
        # test's folder, the goldens are the same on every machine
        relative = Path(os.path.relpath(self.base / surface, self.base)).as_posix()
        with contextlib.chdir(self.base):
            found = discover_passes([Path(d) for d in template_dirs], on_request=True)
            for kind, wanted, known in (("pass", passes, found), ("mesh type", meshes,
                                                                   MESH_TYPES)):
                missing = [w for w in wanted or () if w not in known]
                if missing:
                    pytest.fail(f"shader_golden.build: unknown {kind} '{missing[0]}'; known: "
                                f"{', '.join(known)}", pytrace=False)
            specs = [found[p] for p in passes] if passes else list(default_passes(found).values())
            variants, diagnostics = generate(
                relative, specs, list(meshes or MESH_TYPES), [str(d) for d in include_dirs],
                defines, [Path(d) for d in template_dirs], explicit_passes=bool(passes),
                targets=targets)
            errors = [d for d in diagnostics if d.severity.value == "error"]
            if errors:
                pytest.fail(f"shader_golden.build: {relative} does not compile:\n"
                            f"{render_text(errors)}", pytrace=False)
            if diagnostics:  # warnings: in pytest's warnings summary, not a failure
                warnings.warn(f"shader_golden.build: {relative}:\n{render_text(diagnostics)}",
                              UserWarning, stacklevel=3)
        if not variants:
            pytest.fail(f"shader_golden.build: {relative}: no pass applies to it", pytrace=False)
        files: dict[str, str] = {}
        for variant in variants:  # the stages of the wanted languages, and the reflection
            unwanted = {s.filename for s in variant.stages if s.language not in targets}
            files.update((n, t) for n, t in variant.files.items() if n not in unwanted)
        return files

    def _compare_folder(self, folder: Path, files: dict[str, str]) -> None:
        """Every file against its golden; missing, different and stale files all reported."""
        stale = sorted(p.name for p in folder.iterdir() if p.name not in files) \
            if folder.is_dir() else []
        if self.update:
            from shadergen.util.atomic import write_atomically

            for file, text in files.items():
                path = folder / file
                if not path.exists() or path.read_text(encoding="utf-8") != text:
                    write_atomically(path, text)
            for file in stale:
                (folder / file).unlink()
            return
        missing = sorted(file for file in files if not (folder / file).exists())
        problems = [f"golden files no variant produces any more: {', '.join(stale)}"] \
            if stale else []
        if missing:
            problems.append(f"{len(missing)} golden files missing in {self._shown(folder)}/: "
                            f"{', '.join(missing)}")
        for file, text in sorted(files.items()):
            path = folder / file
            if file in missing:
                continue
            expected = path.read_text(encoding="utf-8")
            if expected != text:
                problems.append("".join(difflib.unified_diff(
                    expected.splitlines(keepends=True), text.splitlines(keepends=True),
                    fromfile=f"{self._shown(path)} (golden)", tofile=f"{file} (generated)",
                    n=2)))
        if problems:
            pytest.fail("generated shaders do not match their golden files:\n"
                        + "\n".join(problems)
                        + "\n(if intended: pytest --update-golden, then review the diff)",
                        pytrace=False)

    # ------------------------------------------------------------ images

    def render(self, scene: str | os.PathLike, aov: str = "color",
               size: tuple[int, int] = (64, 48),
               tolerance: Tolerance | HdrTolerance | tuple[int, float] | float | None = None,
               renderer: str = "lpp", name: str | None = None, hdr: bool = False):
        """Render `scene` (a scene file, relative to the test's folder) with `renderer` (a
        name or alias of the renderer registry) and compare the AOV with
        `golden/.../<name>.<aov>.png` (its tone-mapped 8-bit picture, by `Tolerance`) or,
        with `hdr`, `<name>.<aov>.exr` (its linear float data, by `HdrTolerance`); returns
        what was compared."""
        from shadergen.render.core.scene_file import load_render_scene
        from shadergen.render.registry import RENDERERS
        from shadergen.util.diagnostics import CompileError, render_text

        info = RENDERERS.lookup(renderer)
        if info is None:
            pytest.fail(f"shader_golden.render: unknown renderer '{renderer}'; known: "
                        f"{', '.join(RENDERERS.names())}", pytrace=False)
        if aov not in info.aovs:
            pytest.fail(f"shader_golden.render: renderer '{info.name}' has no AOV '{aov}'; "
                        f"its AOVs: {', '.join(info.aovs)}", pytrace=False)
        try:
            drawing = info.create(load_render_scene(self.base / scene), tuple(size))
            frame = drawing.render()
        except CompileError as error:
            pytest.fail(f"shader_golden.render: {scene}:\n{render_text(error.diagnostics)}",
                        pytrace=False)
        stem = name or Path(scene).stem
        if hdr:
            from shadergen.render.core.aov_data import aov_data

            data = aov_data(frame, aov, drawing.camera.proj)
            if not isinstance(tolerance, HdrTolerance):
                tolerance = HdrTolerance(*(() if tolerance is None else (tolerance,)))
            self._compare_hdr(self._claim(f"{stem}.{aov}.exr"), frame, data, aov, tolerance)
            return data
        if not isinstance(tolerance, Tolerance):
            tolerance = Tolerance(*(tolerance or ()))
        image = frame.image(aov)
        self._compare_image(self._claim(f"{stem}.{aov}.png"), image, tolerance)
        return image

    def _compare_hdr(self, golden: Path, frame, data, aov: str,
                     tolerance: HdrTolerance) -> None:
        import numpy as np

        from shadergen.render.core.aov_data import aov_layout
        from shadergen.render.core.image_io import read_float, write_float

        channels = aov_layout(frame, aov).channels
        if self.update:
            write_float(golden, data, channels, {"shadergen:aov": aov})
            return
        if not golden.exists():
            pytest.fail(f"{self._shown(golden)} is missing: run pytest --update-golden and "
                        "look at it", pytrace=False)
        expected, _ = read_float(golden)
        if expected.shape != data.shape:
            pytest.fail(f"{self._shown(golden)} has shape {expected.shape}, the render "
                        f"{data.shape}", pytrace=False)
        difference = data.astype(np.float64) - expected
        rms = float(np.sqrt(np.mean(expected.astype(np.float64) ** 2)))
        relative = float(np.sqrt(np.mean(difference ** 2))) / max(rms, 1e-30)
        if relative <= tolerance.relative_rmse:
            return
        new = self.scratch / golden.name
        write_float(new, data, channels, {"shadergen:aov": aov})
        pytest.fail(f"render differs from {self._shown(golden)} (linear {aov}): relative RMSE "
                    f"{relative:.3g} (allowed {tolerance.relative_rmse:g}), largest absolute "
                    f"difference {float(np.abs(difference).max()):.3g}\n  this render: {new}"
                    "\n(if intended: pytest --update-golden, then look at the image)",
                    pytrace=False)

    def _compare_image(self, golden: Path, image, tolerance: Tolerance) -> None:
        import numpy as np

        from shadergen.render.core.image_io import read_png, write_png

        if self.update:
            write_png(golden, image)
            return
        if not golden.exists():
            pytest.fail(f"{self._shown(golden)} is missing: run pytest --update-golden and "
                        "look at it", pytrace=False)
        expected = read_png(golden).astype(int)
        if expected.shape != image.shape:
            pytest.fail(f"{self._shown(golden)} is {expected.shape[1]}x{expected.shape[0]}, "
                        f"the render {image.shape[1]}x{image.shape[0]}", pytrace=False)
        difference = np.abs(image.astype(int) - expected)
        largest, mean = int(difference.max()), float(difference.mean())
        if largest <= tolerance.max_levels and mean <= tolerance.mean_levels:
            return
        new, diff = (self.scratch / golden.name, self.scratch / f"diff.{golden.name}")
        write_png(new, image)
        write_png(diff, np.clip(difference * 16, 0, 255).astype(np.uint8))
        beyond = int((difference.max(axis=-1) > tolerance.max_levels).sum())
        pytest.fail(f"image differs from {self._shown(golden)} (8-bit sRGB levels): largest "
                    f"{largest} (allowed {tolerance.max_levels}), mean {mean:.3f} (allowed "
                    f"{tolerance.mean_levels}), {beyond} pixels beyond {tolerance.max_levels}"
                    f"\n  this render: {new}\n  difference x16: {diff}"
                    "\n(if intended: pytest --update-golden, then look at the image)",
                    pytrace=False)

    # ------------------------------------------------------------ bookkeeping

    def _claim(self, name: str) -> Path:
        """A golden entry compared once per test (two calls on one surface need `name=`)."""
        if name in self.used:
            pytest.fail(f"shader_golden: '{name}' is compared twice in one test; give each "
                        "call its own name=", pytrace=False)
        self.used.add(name)
        return self.folder / name

    def stale(self) -> list[Path]:
        """Entries of the test's golden folder that no call of this test compared."""
        if not self.folder.is_dir():
            return []
        return sorted(p for p in self.folder.iterdir() if p.name not in self.used)

    def _shown(self, path: Path) -> str:
        return Path(os.path.relpath(path, self.base)).as_posix()
