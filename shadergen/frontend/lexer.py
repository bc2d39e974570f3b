"""The hand-written lexer that feeds Lark's LALR parser: one master regex, no per-state scan.

Lark's contextual lexer tries, for every token, an alternation of the terminals the
parser's current state accepts (about 60 patterns, one `re.match` call each token, plus
newline counting and a callback for every identifier).  This lexer walks the text once
with a single compiled pattern of the grammar's terminals in Lark's own priority order,
each open-ended one (names, numbers, strings) followed by an empty group named after it
(the regex engine rejects an alternative on its first character without entering a
group), the fixed ones (brackets, operators: a short list of strings each) with none, so
that their kind comes from a dict by the token's text, with whitespace and comments
skipped by the pattern's prefix (group 1), and
feeds each token straight into the parser state (`feed_token`), so no Python generator
or per-token lexer call sits between scanner and parser.

It gives the same tokens as the contextual lexer: the first terminal that matches at a
position is what the contextual lexer picks whenever the current state accepts it; when
it does not (a keyword used as a name, `-` as a unary operator, the `>>` that closes
`Texture2D<vector<float, 4>>`), the token is re-scanned with the terminals that state
accepts, as Lark would.  The type-name lexer hack (`TypeNames`) runs inline.  Anything
this lexer cannot read raises `LexFailure`; the caller then parses again with Lark's own
lexer for the exact diagnostic.
"""

from __future__ import annotations

import re
import re._constants as sre
import re._parser
import sys
from typing import Any

# Whitespace and comments before a token; possessive, so that a failed token match cannot
# give back part of a comment and read its `/` as an operator.  Blanks first: most gaps
# between tokens are blanks only.
_SKIP = r"[ \t\f\r\n]*+(?:(?://[^\n]*|/\*[\s\S]*?\*/)[ \t\f\r\n]*+)*+"
_ONLY_SKIP = re.compile(_SKIP + r"\Z")
_IDENTIFIER = "IDENTIFIER"
_TYPE_NAME = "TYPE_NAME"
_DOT = "DOT"
_END = sys.intern("$END")
_PRIMARY = sys.intern("PRIMARY")
_DECLARATION = sys.intern("DECLARATION")
_DECLARATION_HEAD = sys.intern("DECLARATION_HEAD")
_PARAMETER = sys.intern("PARAMETER")
_BUILT_DECLARATIONS = (_DECLARATION, _DECLARATION_HEAD, _PARAMETER)
# The grammar's terminals for what the lexer built into a node itself (the parser shifts it).
BUILT_TOKENS = (_PRIMARY, *_BUILT_DECLARATIONS)
_WORD = r"([A-Za-z_][A-Za-z0-9_]*+)"
# After a type name, a name and then `=` (a `DECLARATION_HEAD`; `==` is an operator), or an
# optional `: SEMANTIC` and `;` (a `DECLARATION`) or, left unread, `,` or `)` (a `PARAMETER`).
_AFTER_TYPE_NAME = re.compile(_SKIP + _WORD + _SKIP + r"(?:(=)(?!=)|(?::" + _SKIP + _WORD
                              + _SKIP + r")?(;|(?=[,)])))")
# One more `.member` after a name or member, not a method call (the parser reads those);
# blanks and comments between are skipped as the master pattern skips them.
_AFTER_NAME = re.compile(_SKIP + r"(?:\." + _SKIP + _WORD + r"(?!" + _SKIP + r"\())?")


class LexFailure(Exception):
    """Text this lexer cannot read; the caller falls back to Lark for the diagnostic."""


def _node_token_class(token_class: Any) -> Any:
    """`token_class` with a `node`: the token of what the lexer built itself (an operand,
    `PRIMARY`; a declaration, its head or a parameter: `_BUILT_DECLARATIONS`)."""

    class NodeToken(token_class):
        __slots__ = ("node",)

    return NodeToken


def _lark_order(terminals: list) -> list:
    """Terminals in the order Lark's scanner tries them (lark/lexer.py, BasicLexer)."""
    return sorted(terminals, key=lambda t: (-t.priority, -t.pattern.max_width,
                                            -len(t.pattern.value), t.name))


# The most common tokens, which the master pattern tries first where that cannot change
# which terminal matches (`_frequent_first`): the regex engine tries the alternatives of
# the pattern one by one, and Lark's order puts the operators and numbers first.
_FREQUENT = ("IDENTIFIER", "LPAR", "RPAR", "COMMA", "SEMICOLON", "DOT", "LSQB", "RSQB",
             "LBRACE", "RBRACE")
_CATEGORIES = {sre.CATEGORY_DIGIT: r"\d", sre.CATEGORY_NOT_DIGIT: r"\D",
               sre.CATEGORY_SPACE: r"\s", sre.CATEGORY_NOT_SPACE: r"\S",
               sre.CATEGORY_WORD: r"\w", sre.CATEGORY_NOT_WORD: r"\W"}
_REPEATS = (sre.MAX_REPEAT, sre.MIN_REPEAT, sre.POSSESSIVE_REPEAT)


def _first_items(items: list) -> list | None:
    """The character-set items (as the regex parser writes them) that the first character
    of a match of the parsed pattern `items` comes from; None where that is not worked out
    here (a pattern that can match the empty string, a negated set, flags, lookarounds)."""
    if not items:
        return None
    op, arg = items[0]
    if op is sre.LITERAL:
        return [(sre.LITERAL, arg)]
    if op is sre.IN:
        return None if arg[0][0] is sre.NEGATE else list(arg)
    if op is sre.SUBPATTERN:
        _group, add_flags, del_flags, pattern = arg
        return None if add_flags or del_flags else _first_items(list(pattern))
    if op is sre.BRANCH:
        found: list = []
        for branch in arg[1]:
            first = _first_items(list(branch))
            if first is None:
                return None
            found += first
        return found
    if op in _REPEATS and arg[0] >= 1:
        return _first_items(list(arg[2]))
    return None


def _first_class(regexp: str) -> re.Pattern | None:
    """A one-character pattern for the characters a match of `regexp` can start with."""
    items = _first_items(list(re._parser.parse(regexp)))
    parts: list[str] = []
    for op, arg in items or ():
        if op is sre.LITERAL:
            parts.append(re.escape(chr(arg)))
        elif op is sre.RANGE:
            parts.append(f"{re.escape(chr(arg[0]))}-{re.escape(chr(arg[1]))}")
        elif op is sre.CATEGORY and arg in _CATEGORIES:
            parts.append(_CATEGORIES[arg])
        else:
            return None
    return re.compile(f"[{''.join(parts)}]") if parts else None


def _first_chars(regexp: str) -> set[str] | None:
    """The characters a match of `regexp` can start with, where they are a short list."""
    return _chars_of_set(_first_items(list(re._parser.parse(regexp))) or []) or None


_MOST_STRINGS = 256  # a terminal matching more strings than this is read by its group


def _strings(items: list) -> set[str] | None:
    """Every string a match of the parsed pattern `items` can be, where that is a short list
    made of literals, sets of them, alternations and non-capturing groups; None for anything
    else (repeats, classes, negated sets, lookarounds, flags, capturing groups): a pattern
    whose match at a position depends only on whether the text there starts with one of
    its strings."""
    found = {""}
    for op, arg in items:
        if op is sre.LITERAL:
            choices: set[str] | None = {chr(arg)}
        elif op is sre.IN:
            choices = _chars_of_set(arg)
        elif op is sre.BRANCH:
            choices = set()
            for branch in arg[1]:
                more = _strings(list(branch))
                if more is None:
                    return None
                choices |= more
        elif op is sre.SUBPATTERN and arg[0] is None and not arg[1] and not arg[2]:
            choices = _strings(list(arg[3]))
        else:
            return None
        if choices is None or len(found) * len(choices) > _MOST_STRINGS:
            return None
        found = {start + choice for start in found for choice in choices}
    return found


def _chars_of_set(items: list) -> set[str] | None:
    """The characters of a character set's parsed items: literals and short ranges only."""
    chars: set[str] = set()
    for op, arg in items:
        if op is sre.LITERAL:
            chars.add(chr(arg))
        elif op is sre.RANGE and arg[1] - arg[0] < _MOST_STRINGS:
            chars.update(chr(code) for code in range(arg[0], arg[1] + 1))
        else:
            return None
    return chars


def _frequent_first(ordered: list) -> list:
    """`ordered` (Lark's order) with the `_FREQUENT` terminals moved to the front, each only
    if no terminal before it in Lark's order can match a text starting with a character it
    can start with: then no text matches both, and the first match is the same terminal."""
    position = {t.name: index for index, t in enumerate(ordered)}
    moved = []
    for name in _FREQUENT:
        if name not in position:
            continue
        terminal = ordered[position[name]]
        chars = _first_chars(terminal.pattern.to_regexp())
        if chars is None:
            continue
        before = [_first_class(t.pattern.to_regexp()) for t in ordered[:position[name]]]
        if all(other is not None and not any(other.match(c) for c in chars)
               for other in before):
            moved.append(terminal)
    return moved + [t for t in ordered if t not in moved]


class FastLexer:
    """Scans preprocessed text and drives one LALR parse with the tokens.

    Built once per process from a `lark.Lark` LALR parser (its terminals and parse
    table); `parse` is then called once per file.
    """

    def __init__(self, parser: Any, token_class: Any, cython: bool,
                 known_types: frozenset[str] = frozenset(), operands: Any = None) -> None:
        """`known_types`: the names that are types before any declaration (built-ins);
        `operands`: the builders of the nodes this lexer makes itself (`name_node`,
        `member_node`, `declaration_node`, `declaration_head`, `parameter_node`: the
        `ast_builder` module), None for none."""
        conf = parser.lexer_conf
        self._ignore = frozenset(conf.ignore)
        identifier = conf.terminals_by_name[_IDENTIFIER]
        identifier_re = re.compile(identifier.pattern.to_regexp())
        ordered = _lark_order(list(conf.terminals))
        # Keywords are string terminals the IDENTIFIER pattern also matches: Lark lexes them
        # as IDENTIFIER and retypes them when the parser state accepts the keyword.
        self._keywords = {t.pattern.value: sys.intern(t.name) for t in ordered
                          if t.pattern.type == "str" and t.priority == identifier.priority
                          and identifier_re.fullmatch(t.pattern.value)}
        keyword_names = set(self._keywords.values())
        self._ordered = [t for t in ordered if t.name not in keyword_names]
        scanned = _frequent_first([t for t in self._ordered if t.name not in self._ignore])
        self.order = [t.name for t in scanned]  # the master pattern's terminals (tests)
        # Group 1 is the skipped text, so a token starts where it ends.  A fixed terminal's
        # kind is the first in the pattern's order that has the token's text among its
        # strings (`_fixed`): an earlier one with that string would have matched there
        # instead.  Such a token closes no group after group 1, so its `lastindex` is 1, and
        # a match object costs the regex engine a step per group of the pattern.  Each other
        # terminal's group is an empty one after its pattern, so that the alternative starts
        # with the pattern's first character or class: the regex engine then passes over an
        # alternative that cannot match with one test, without entering a group.
        self._fixed: dict[str, str] = {}
        alternatives = []
        for terminal in scanned:
            regexp = terminal.pattern.to_regexp()
            strings = _strings(list(re._parser.parse(regexp)))
            if strings is None:
                alternatives.append(f"(?:{regexp})(?P<{terminal.name}>)")
                continue
            alternatives.append(f"(?:{regexp})")
            for string in strings:
                self._fixed.setdefault(string, sys.intern(terminal.name))
        self._master = re.compile(f"({_SKIP})(?:" + "|".join(alternatives) + ")")
        # A token's kind by its match's `lastindex`: None (group 1) for a fixed terminal's.
        self._kinds: list[str | None] = [None] * (self._master.groups + 1)
        for name, index in self._master.groupindex.items():
            self._kinds[index] = sys.intern(name)  # as the parse table's keys are
        self.lalr = parser.parser.parser
        self._states = self.lalr._parse_table.states
        # Each state's actions by state number (a list index is cheaper than a dict lookup).
        self._rows = [self._states[state] for state in range(len(self._states))]
        self._specials = dict.fromkeys(known_types, _TYPE_NAME)
        self._specials.update(self._keywords)
        self._state_scanners: dict[Any, re.Pattern] = {}
        self._token = token_class
        self._cython = cython
        self._operands = operands
        # The states where a declaration or parameter the lexer builds may come next.
        self._declaring = [operands is not None and any(kind in row for kind in
                                                        _BUILT_DECLARATIONS)
                           for row in self._rows]
        self._node_token = _node_token_class(token_class)

    def _state_scanner(self, state: Any) -> re.Pattern:
        """The alternation Lark's contextual lexer uses in `state` (keywords excepted)."""
        scanner = self._state_scanners.get(state)
        if scanner is None:
            accepted = set(self._states[state]) | self._ignore | {_IDENTIFIER}
            terminals = [t for t in self._ordered if t.name in accepted]
            scanner = re.compile("|".join(f"(?P<{t.name}>{t.pattern.to_regexp()})"
                                          for t in terminals))
            self._state_scanners[state] = scanner
        return scanner

    def scan(self, text: str, kept: list | None = None) -> int:
        """Only the scanning and token objects of `parse`, with no parser (so no keyword or
        `>>` decisions); for the front-end benchmark's lexer row and the tests, which pass
        `kept` for the tokens.  Returns the token count."""
        make = self._token
        kinds = self._kinds
        fixed = self._fixed
        scan = self._master.match
        count = pos = 0
        end = len(text)
        while pos < end:
            match = scan(text, pos)
            if match is None:
                break
            kind = kinds[match.lastindex]
            start = match.end(1)
            pos = match.end()
            value = text[start:pos]
            if kind is None:
                kind = fixed[value]
            if self._cython:
                token = make(kind, value, start)
                token.end_pos = pos
            else:
                token = make(kind, value, start, None, None, None, None, pos)
            if kept is not None:
                kept.append(token)
            count += 1
        return count

    def parse(self, text: str, type_names: Any, parser: Any = None) -> Any:
        """Parse `text`; `type_names` is the reset `TypeNames` (the names the text declares as
        types so far, and where `struct` and `typedef` declare them); `parser` is another
        LALR `_Parser` over the same table (the benchmark's, building no tree), else the
        grammar's.

        Where the parser's state takes an operand, a name with the `.member`s after it is
        built into its node here and fed as one `PRIMARY` token (no tokens, reductions and
        builder calls per member); where it takes a declaration, `T name;` and
        `T name : SEMANTIC;` are one `DECLARATION` token, a local declaration's `T name =`
        one `DECLARATION_HEAD` token, and a parameter `T name : SEMANTIC` one `PARAMETER`
        token.
        Syntax errors surface as Lark's `UnexpectedInput` (from the parser) or `LexFailure`.
        """
        parser = parser or self.lalr.parser
        interactive = parser.parse(None, "start", start_interactive=True)
        parser_state = interactive.parser_state
        feed = parser_state.feed_token
        state_stack = parser_state.state_stack
        rows = self._rows
        specials = self._specials
        kinds = self._kinds
        fixed = self._fixed
        names = type_names.names
        declared = type_names._declared
        make = self._token
        cython = self._cython
        operand = self._operand if self._operands is not None else None
        declaring = self._declaring
        previous = None
        pos = 0
        end = len(text)
        scan = self._master.match
        while True:
            match = scan(text, pos)
            if match is None:
                if _ONLY_SKIP.match(text, pos) is not None:
                    break
                raise LexFailure(pos)
            kind = kinds[match.lastindex]
            start = match.end(1)
            pos = match.end()
            value = text[start:pos]
            if kind is None:
                kind = fixed[value]
            row = rows[state_stack[-1]]
            if kind == _IDENTIFIER:
                built = None  # a token of what the lexer builds itself, from here
                # One lookup tells keywords and built-in type names from other identifiers.
                special = specials.get(value)
                if special is None:
                    if value in names:
                        if previous != _DOT:
                            kind = _TYPE_NAME
                    elif start in declared:
                        names.add(value)
                    elif (operand is not None and text.startswith(".", pos)
                          and _PRIMARY in row):
                        built = operand(text, value, start, pos)
                elif special == _TYPE_NAME:
                    if previous != _DOT:
                        kind = _TYPE_NAME
                elif special in row:
                    kind = special
                elif value in names:  # a keyword not allowed here, declared as a type name
                    if previous != _DOT:
                        kind = _TYPE_NAME
                elif start in declared:
                    names.add(value)
                if built is None and kind == _TYPE_NAME and declaring[state_stack[-1]]:
                    built = self._declaration(text, value, start, pos, names, declared, row)
                if built is not None:
                    feed(built)
                    previous = built.type
                    pos = built.end_pos
                    if pos >= end:
                        break
                    continue
            elif kind not in row:
                kind, pos = self._rescan(text, start, state_stack[-1])
                value = text[start:pos]
            if cython:
                token = make(kind, value, start)
                token.end_pos = pos
            else:
                token = make(kind, value, start, None, None, None, None, pos)
            feed(token)
            previous = kind
            if pos >= end:
                break
        if cython:
            final = make(_END, "", pos)
            final.end_pos = pos
        else:
            final = make(_END, "", pos, None, None, None, None, pos)
        return feed(final, True)

    def _operand(self, text: str, name: str, start: int, end: int) -> Any:
        """The `PRIMARY` token of the name `name` at `start` (ending at `end`) with the
        `.member`s after it; None where the first member is a method call (the parser reads
        it)."""
        follow = _AFTER_NAME.match(text, end)
        member = follow[1]
        if member is None:
            return None
        node = self._operands.name_node(name, start, end)
        member_node = self._operands.member_node
        while member is not None:
            end = follow.end()
            node = member_node(node, member, end)
            follow = _AFTER_NAME.match(text, end)
            member = follow[1]
        return self._node_token_for(_PRIMARY, name, start, end, node)

    def _declaration(self, text: str, type_name: str, start: int, end: int, names: set,
                     declared: set, row: dict) -> Any:
        """After the type name `type_name` at `start` (ending at `end`), where the parser's
        actions `row` take it: the `DECLARATION` token of `type_name name;` or `type_name
        name : SEMANTIC;`, the `DECLARATION_HEAD` token of `type_name name =`, or the
        `PARAMETER` token of `type_name name` or `type_name name : SEMANTIC` before `,` or
        `)`.  None for anything else, or where a word is a keyword or a type (the parser
        reads those)."""
        match = _AFTER_TYPE_NAME.match(text, end)
        if match is None:
            return None
        specials = self._specials
        name = match[1]
        name_start, name_end = match.span(1)
        if name in specials or name in names or name_start in declared:
            return None
        operands = self._operands
        if match[2] is not None:
            if _DECLARATION_HEAD not in row:
                return None
            node = operands.declaration_head(type_name, start, end, name, name_start, name_end)
            return self._node_token_for(_DECLARATION_HEAD, type_name, start, match.end(), node)
        kind = _DECLARATION if match[4] else _PARAMETER
        if kind not in row:
            return None
        semantic = match[3]
        if semantic is None:
            semantic_start = semantic_end = -1
        else:
            semantic_start, semantic_end = match.span(3)
            if semantic in specials or semantic in names or semantic_start in declared:
                return None
        build = operands.declaration_node if kind is _DECLARATION else operands.parameter_node
        node = build(type_name, start, end, name, name_start, name_end, semantic,
                     semantic_start, semantic_end)
        return self._node_token_for(kind, type_name, start, match.end(), node)

    def _node_token_for(self, kind: str, value: str, start: int, end: int, node: Any) -> Any:
        """A token of `kind` standing for `node`, which the parser shifts in its place."""
        if self._cython:
            token = self._node_token(kind, value, start)
            token.end_pos = end
        else:
            token = self._node_token(kind, value, start, None, None, None, None, end)
        token.node = node
        return token

    def _rescan(self, text: str, start: int, state: Any) -> tuple[str, int]:
        """The token the contextual lexer reads at `start` in `state`: (type, end)."""
        match = self._state_scanner(state).match(text, start)
        if match is None or match.lastgroup in self._ignore or match.lastgroup == _IDENTIFIER:
            raise LexFailure(start)
        return sys.intern(match.lastgroup), match.end()
