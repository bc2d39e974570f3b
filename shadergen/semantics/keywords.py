"""Keyword variants (Unity's `multi_compile`): the surface's `Keywords` block as data.

`Keywords { FOG_LINEAR FOG_EXP; _ DETAIL; };` declares two sets; a variant enables
one keyword of each set, `_` standing for "none of this set".  An enabled keyword is
defined (as `1`) when the surface is preprocessed, so `#ifdef DETAIL` picks the code;
the first name of a set is its default.  A combination is spelled by its enabled
keywords in declaration order; the variant's surface name (its output folder and
variant key) is the file's name plus `+KEYWORD` for each (README "Keyword variants").
"""

from __future__ import annotations

import difflib
import itertools
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from shadergen.util.diagnostics import Diagnostic, Note
from shadergen.util.source import Location, Span

if TYPE_CHECKING:  # the AST is loaded only when a Keywords block is read: a build that finds
    from shadergen.frontend import ast  # everything in its cache loads no compiler module

NONE = "_"
MAX_COMBINATIONS = 256  # more is a diagnostic: a build of every combination would explode


class KeywordError(ValueError):
    """Keywords a scene object (or caller) enables that the surface cannot take."""


@dataclass(frozen=True)
class KeywordSet:
    names: tuple[str, ...]      # as written, "_" included
    span: Span | None = None

    @property
    def keywords(self) -> tuple[str, ...]:
        return tuple(n for n in self.names if n != NONE)

    @property
    def default(self) -> str | None:
        return None if self.names[0] == NONE else self.names[0]


@dataclass(frozen=True)
class Keywords:
    """The declared sets; empty when the surface has no `Keywords` block."""

    sets: tuple[KeywordSet, ...] = ()

    @property
    def declared(self) -> tuple[str, ...]:
        return tuple(k for s in self.sets for k in s.keywords)

    def combinations(self) -> list[tuple[str, ...]]:
        """Every combination, in declaration order (the defaults first)."""
        choices = [[None if n == NONE else n for n in s.names] for s in self.sets]
        return [tuple(k for k in combo if k is not None) for combo in itertools.product(*choices)]

    def resolve(self, enabled: Sequence[str]) -> tuple[str, ...]:
        """The combination that enables `enabled` (each set not named takes its default)."""
        chosen: dict[int, str] = {}
        for name in enabled:
            index = next((i for i, s in enumerate(self.sets) if name in s.keywords), None)
            if index is None:
                raise KeywordError(unknown_keyword(name, self.declared))
            if index in chosen and chosen[index] != name:
                raise KeywordError(f"keywords '{chosen[index]}' and '{name}' are of the same "
                                   f"set ({' '.join(self.sets[index].names)}): enable one")
            chosen[index] = name
        return tuple(k for i, s in enumerate(self.sets)
                     if (k := chosen.get(i, s.default)) is not None)


_COMMENTS = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_BLOCK = re.compile(r"\bKeywords\s*\{[^}]*\}")


def declared_keywords(text: str) -> Keywords:
    """The keyword sets a surface's text declares, read without preprocessing it (which
    needs a combination first): its one `Keywords` block, comments aside.  A block that
    does not parse gives none here; checking the surface reports it."""
    if "Keywords" not in text:
        return Keywords()
    found = _BLOCK.search(_COMMENTS.sub(" ", text))
    if found is None:
        return Keywords()
    from shadergen.frontend.parse import parse
    from shadergen.util.diagnostics import CompileError

    try:
        keywords, problems = keyword_sets(parse(found.group(0)))
    except CompileError:
        return Keywords()
    return Keywords() if problems else keywords


def unknown_keyword(name: str, declared: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, list(declared), n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    known = ", ".join(declared) if declared else "none: the surface has no Keywords block"
    return f"unknown keyword '{name}'{hint}; the surface declares: {known}"


def suffix(combination: Sequence[str]) -> str:
    """`+A+B`: what a combination adds to the surface name (nothing for none enabled)."""
    return "".join(f"+{k}" for k in combination)


def defines(combination: Sequence[str]) -> dict[str, str]:
    return dict.fromkeys(combination, "1")


def keyword_sets(unit: ast.TranslationUnit) -> tuple[Keywords, list[Diagnostic]]:
    """The surface's keyword sets and what is wrong with its `Keywords` block."""
    from shadergen.frontend import ast

    blocks = [d for d in unit.decls if isinstance(d, ast.KeywordsBlock)]
    problems: list[Diagnostic] = []
    if not blocks:
        return Keywords(), problems
    for extra in blocks[1:]:
        problems.append(Diagnostic.error(
            "a surface has one Keywords block; put every keyword set in it", extra.span,
            [Note("the first one", blocks[0].span.begin if blocks[0].span else None)]))
    seen: dict[str, int] = {}
    sets = []
    for index, names in enumerate(blocks[0].sets):
        for name in names:
            if name == NONE:
                continue
            if name in seen:
                where = "in this set" if seen[name] == index else "in another set"
                problems.append(Diagnostic.error(
                    f"keyword '{name}' is declared twice ({where}); a keyword belongs to one "
                    "set", blocks[0].span))
            seen[name] = index
        if names.count(NONE) > 1 or names == [NONE]:
            problems.append(Diagnostic.error(
                f"keyword set '{' '.join(names)}' needs at least one keyword and at most one "
                "'_' (none of the set)", blocks[0].span))
        sets.append(KeywordSet(tuple(names), blocks[0].span))
    keywords = Keywords(tuple(sets))
    if not problems and len(keywords.combinations()) > MAX_COMBINATIONS:
        problems.append(Diagnostic.error(
            f"the Keywords block makes {len(keywords.combinations())} combinations (at most "
            f"{MAX_COMBINATIONS}); split the surface or drop a set", blocks[0].span))
    return keywords, problems


def check_tested_names(keywords: Keywords, tested: Sequence[tuple[str, Location]],
                       macros: Mapping[str, str]) -> list[Diagnostic]:
    """Conditionals that test a name close to a keyword but not one: a typo builds the same
    code in every variant."""
    declared = set(keywords.declared)
    problems = []
    reported: set[str] = set()
    for name, where in tested:
        if name in declared or name in macros or name in reported:
            continue
        close = difflib.get_close_matches(name, sorted(declared), n=1, cutoff=0.8)
        if close:
            reported.add(name)
            problems.append(Diagnostic.warning(
                f"'{name}' is not a keyword of this surface (did you mean '{close[0]}'?); "
                f"as written it is never defined, in any variant", where))
    return problems


def check_untested_sets(keywords: Keywords, tested: set[str]) -> list[Diagnostic]:
    """Keyword sets none of whose keywords any conditional of any combination tests."""
    problems = []
    for keyword_set in keywords.sets:
        if not tested & set(keyword_set.keywords):
            listed = ", ".join(f"'{k}'" for k in keyword_set.keywords)
            many = len(keyword_set.keywords) > 1
            problems.append(Diagnostic.warning(
                f"keyword{'s' if many else ''} {listed} {'are' if many else 'is'} declared but "
                "no #ifdef / #if defined() tests it: the set's variants are all the same",
                keyword_set.span))
    return problems
