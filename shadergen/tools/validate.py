"""Validate a generated HLSL shader with glslang and spirv-val, blaming the right party.

shadergen's own front end accepts a subset of HLSL; only a real compiler shows
that a generated shader is valid.  Generated files carry `#line N "path"`
directives: text copied from the user's surface file names that file, text
from shadergen's templates names the generated file itself.  So the file
glslang reports decides whose fault an error is: the user's (a diagnostic
with a caret in their file, exit 1) or shadergen's (an internal error, exit 3).

glslang (13.1) quirks this module copes with:

* every message goes to stdout, after a line echoing the input path;
* one real error is followed by follow-on errors on the same line
  ("Could not perform requested binary operation", "'declaration' : Expected")
  and a `file(line): error at column N, HLSL parsing failed.` line whose
  column is the token where parsing stopped, usually the one *after* the culprit;
* without a file name (`#line N M`) it prints the source-string number instead;
* it may exit 0 yet print "Missing functionality: ..." and write invalid SPIR-V
  (multi-element matrix swizzles), or crash with SIGSEGV on the same construct,
  so a clean exit is only trusted once spirv-val accepts the output;
* a missing entry point is only a linker WARNING, with exit code 0.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from shadergen.tools.glslang import find_tool
from shadergen.util.diagnostics import Diagnostic
from shadergen.util.source import Location, SourceFile

# glslang's stage names, and the HLSL file suffixes that mean them
_STAGES = {**{s: s for s in ("vert", "tesc", "tese", "geom", "frag", "comp")},
           "vs": "vert", "hs": "tesc", "ds": "tese", "gs": "geom", "ps": "frag", "cs": "comp"}

# `ERROR: file:line: 'token' : reason`; the file may itself contain ':' or digits.
_MESSAGE = re.compile(r"^(?P<kind>ERROR|WARNING): (?P<file>.*?):(?P<line>\d+): (?P<text>'.*)$")
_PARSE_FAILED = re.compile(
    r"^(?P<file>.*)\((?P<line>\d+)\): error at column (?P<column>\d+), (?P<text>.*)$")
_LINK = re.compile(r"^(?P<kind>ERROR|WARNING): Linking \w+ stage: (?P<text>.*)$")
_LOGGER = re.compile(
    r"^(?P<kind>Missing functionality|TBD functionality|error|warning): (?P<text>.*)$")
_NOISE = re.compile(r"^(?:ERROR: \d+ compilation errors?\..*"
                    r"|SPIR-V is not generated for failed compile or link)$")
_TOKEN_REASON = re.compile(r"^'(?P<token>.*?)' : (?P<reason>.*)$")
_QUALIFIED_TYPE = re.compile(r"'\s*(?:temp|in|out|inout|const|uniform|global)\s+")
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_OPERATOR_CHARS = "=!<>+-*/%&|^"


@dataclass
class ValidationResult:
    ok: bool
    user_errors: list[Diagnostic] = field(default_factory=list)
    internal_errors: list[str] = field(default_factory=list)
    warnings: list[Diagnostic] = field(default_factory=list)
    spirv: bytes | None = None


@dataclass
class _Message:
    """One `ERROR:`/`WARNING:` line of glslang's output."""

    error: bool
    file: str | None  # None: no file name (a source-string number)
    line: int
    raw: str  # glslang's text: `'token' : reason`

    @property
    def key(self) -> tuple[str | None, int]:
        return self.file, self.line


def validate_hlsl(path: Path, stage: str, entry: str = "main") -> ValidationResult:
    """Compile `path` and check its SPIR-V; say whose fault each problem is.

    stage is glslang's stage name or the file suffix (vert/vs, frag/ps, comp/cs, ...).  Runs
    `glslangValidator -D -V -S <stage> -e <entry> -o <tmp.spv> <path>`, then spirv-val
    (default target environment: Vulkan's block-layout rules reject HLSL cbuffer packing).
    Raises ToolError when either tool is missing.
    """
    glslang_stage = _STAGES.get(stage)
    if glslang_stage is None:
        raise ValueError(f"unknown shader stage {stage!r}: expected one of {sorted(_STAGES)}")
    glslang = find_tool("glslangValidator")
    spirv_val = find_tool("spirv-val")
    path = Path(path)
    with tempfile.TemporaryDirectory(prefix="shadergen-") as folder:
        output = Path(folder) / "out.spv"
        run = glslang.run(["-D", "-V", "-S", glslang_stage, "-e", entry,
                           "-o", str(output), str(path)])
        text = (run.stdout + run.stderr).decode(errors="replace")
        result = _Interpreter(path).interpret(text)
        failed_quietly = not result.user_errors and not result.internal_errors
        if run.returncode < 0:
            result.internal_errors.append(
                f"{path}: glslangValidator crashed ({_signal_name(run)}); glslang 13.1 does so "
                "on some multi-element matrix swizzles (m._m00_m11)" + _quote_output(text))
        elif run.returncode != 0 and failed_quietly:
            result.internal_errors.append(
                f"{path}: glslangValidator failed (exit {run.returncode}) without saying where"
                + _quote_output(text))
        elif run.returncode == 0:
            if output.is_file():
                result.spirv = output.read_bytes()
                check = spirv_val.run([str(output)])
                if check.returncode != 0:
                    report = (check.stdout + check.stderr).decode(errors="replace")
                    result.internal_errors.append(
                        f"{path}: spirv-val rejected the SPIR-V glslang made"
                        + _quote_output(report))
            else:
                result.internal_errors.append(f"{path}: glslangValidator exited 0 but wrote no "
                                              "SPIR-V" + _quote_output(text))
    result.ok = not result.user_errors and not result.internal_errors
    if not result.ok:
        result.spirv = None
    return result


def validate_spirv(path: Path) -> ValidationResult:
    """spirv-val on a SPIR-V module shadergen wrote (a failure is shadergen's: the user's
    errors were found when glslang compiled it).  Raises ToolError when it is missing."""
    path = Path(path)
    check = find_tool("spirv-val").run([str(path)])
    if check.returncode != 0:
        report = (check.stdout + check.stderr).decode(errors="replace")
        return ValidationResult(False, internal_errors=[
            f"{path}: spirv-val rejected the SPIR-V" + _quote_output(report)])
    return ValidationResult(True, spirv=path.read_bytes())


def _signal_name(run: subprocess.CompletedProcess) -> str:
    number = -run.returncode
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _quote_output(text: str) -> str:
    text = text.strip()
    return ":\n" + "\n".join("  " + line for line in text.splitlines()) if text else ""


class _Interpreter:
    """Turns glslang's printed output for one generated file into a ValidationResult."""

    def __init__(self, generated: Path) -> None:
        self.generated = generated
        self.sources: dict[str, SourceFile] = {}

    def interpret(self, text: str) -> ValidationResult:
        result = ValidationResult(ok=False)
        messages: list[_Message] = []
        parse_failed: dict[tuple[str | None, int], int] = {}
        for line in text.splitlines():
            line = line.rstrip()
            if not line or _NOISE.match(line) or self._is_echo(line):
                continue
            if match := _MESSAGE.match(line):
                messages.append(_Message(match["kind"] == "ERROR", _file_name(match["file"]),
                                         int(match["line"]), match["text"].strip()))
            elif match := _PARSE_FAILED.match(line):
                key = (_file_name(match["file"]), int(match["line"]))
                parse_failed.setdefault(key, int(match["column"]))
            elif match := _LINK.match(line):
                self._link_message(match["kind"], match["text"], result)
            elif match := _LOGGER.match(line):
                self._logger_message(match["kind"], match["text"], result)
            else:
                result.internal_errors.append(f"{self.generated}: unrecognised glslang output: "
                                              f"{line}")
        seen_errors: set[tuple[str | None, int]] = set()
        seen_warnings: set[tuple[str | None, int, str]] = set()
        for message in messages:
            if message.error:
                if message.key in seen_errors:
                    continue  # a follow-on error of the first one on this line
                seen_errors.add(message.key)
                self._error(message, parse_failed.get(message.key), result)
            elif (*message.key, message.raw) not in seen_warnings:
                seen_warnings.add((*message.key, message.raw))
                result.warnings.append(Diagnostic.warning(
                    _readable(message.raw), self._location(message, None)))
        for key, column in parse_failed.items():
            if key not in seen_errors:  # parsing failed with no error of its own: report that
                self._error(_Message(True, key[0], key[1], "'' : HLSL parsing failed"),
                            column, result)
        return result

    def _is_echo(self, line: str) -> bool:
        """glslangValidator first prints the name of the file it compiles."""
        return line == str(self.generated) or line == self.generated.name

    def _error(self, message: _Message, column: int | None, result: ValidationResult) -> None:
        if self._is_generated(message.file):
            where = f"{self.generated}:{message.line}"
            result.internal_errors.append(f"{where}: glslang error in generated code: "
                                          f"{message.raw}")
        elif message.file is None:
            result.internal_errors.append(
                f"{self.generated}: glslang error at line {message.line} of a source string "
                f"with no file name: {message.raw}")
        else:
            result.user_errors.append(Diagnostic.error(_readable(message.raw),
                                                       self._location(message, column)))

    def _link_message(self, kind: str, text: str, result: ValidationResult) -> None:
        if kind == "ERROR" or "entry point" in text.lower():
            result.internal_errors.append(f"{self.generated}: glslang linker: {text}")
        else:
            result.warnings.append(Diagnostic.warning(f"glslang linker: {text}"))

    def _logger_message(self, kind: str, text: str, result: ValidationResult) -> None:
        if kind == "warning":
            result.warnings.append(Diagnostic.warning(f"glslang SPIR-V back end: {text}"))
        else:
            result.internal_errors.append(
                f"{self.generated}: glslang SPIR-V back end: {kind}: {text}")

    def _is_generated(self, name: str | None) -> bool:
        if name is None:
            return False
        mine = str(self.generated)
        if name == self.generated.name:  # templates' `#line` names the file without a folder
            return True
        if os.path.normpath(name) == os.path.normpath(mine):
            return True
        if os.path.abspath(name) == os.path.abspath(mine):
            return True
        try:
            return os.path.samefile(name, mine)
        except OSError:
            return False

    def _location(self, message: _Message, parse_column: int | None) -> Location:
        name = message.file if message.file is not None else str(self.generated)
        source = self._source(name)
        token, reason = _split(message.raw)
        if reason == "Expected":  # the token is what was expected, not what is there
            token = ""
        column = _column(source.line_text(message.line), token, parse_column)
        return Location(source, message.line, column)

    def _source(self, name: str) -> SourceFile:
        """The file a message names, read once; empty text when it cannot be found."""
        if name not in self.sources:
            text = ""
            for candidate in (Path(name), self.generated.parent / name):
                if candidate.is_file():
                    text = SourceFile.read(candidate).text
                    break
            self.sources[name] = SourceFile(name, text)
        return self.sources[name]


def _file_name(text: str) -> str | None:
    """glslang's file field; a bare number is a source string without a name."""
    return None if not text or text.isdigit() else text


def _split(raw: str) -> tuple[str, str]:
    """(token, reason) of `'token' : reason`."""
    match = _TOKEN_REASON.match(raw)
    if match is None:
        return "", raw
    return match["token"], " ".join(match["reason"].split())


def _readable(raw: str) -> str:
    """`'undefinedThing' : unknown variable` -> `undefinedThing: unknown variable`."""
    token, reason = _split(raw)
    reason = _QUALIFIED_TYPE.sub("'", reason)
    if reason == "Expected":
        return f"expected {token}" if token else "syntax error"
    if not _IDENTIFIER.fullmatch(token):  # '[' or '=' adds nothing the caret doesn't show
        return reason
    return f"'{token}': {reason}"


def _occurrences(text: str, token: str) -> list[int]:
    """1-based columns where `token` stands on its own in `text`."""
    if not token:
        return []
    identifier = _IDENTIFIER.fullmatch(token) is not None
    columns = []
    start = text.find(token)
    while start >= 0:
        before = text[start - 1] if start > 0 else " "
        after = text[start + len(token)] if start + len(token) < len(text) else " "
        if identifier:
            alone = not (before.isalnum() or before == "_" or after.isalnum() or after == "_")
        else:
            alone = before not in _OPERATOR_CHARS and after not in _OPERATOR_CHARS
        if alone:
            columns.append(start + 1)
        start = text.find(token, start + 1)
    return columns


def _column(text: str, token: str, parse_column: int | None) -> int:
    """Where to put the caret: the culprit token if it is on the line, else where parsing stopped.

    glslang's "error at column N" is the token the parser stopped at, which is
    usually just after the culprit; so prefer the token's last occurrence before it.
    """
    found = _occurrences(text, token)
    if parse_column is not None:
        before = [column for column in found if column <= parse_column]
        return before[-1] if before else max(parse_column, 1)
    return found[0] if found else 1


def validate_glsl(path: Path, stage: str) -> ValidationResult:
    """Compile generated GLSL with glslang's GLSL front end (OpenGL semantics).

    User code was proven on the HLSL side, so every problem here is shadergen's:
    each is an internal error.
    """
    glslang_stage = _STAGES.get(stage)
    if glslang_stage is None:
        raise ValueError(f"unknown shader stage {stage!r}: expected one of {sorted(_STAGES)}")
    run = find_tool("glslangValidator").run(["-S", glslang_stage, str(path)])
    text = (run.stdout + run.stderr).decode(errors="replace")
    result = ValidationResult(ok=run.returncode == 0)
    if run.returncode != 0:
        result.internal_errors.append(f"{path}: glslang rejected the generated GLSL"
                                      + _quote_output(text))
    return result
