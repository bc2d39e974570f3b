"""Builds AST nodes directly from Lark's LALR reductions (no intermediate parse tree).

Each method is named after a grammar rule (or its `-> alias`) and receives the
rule's children: AST nodes, lists built by child rules, and the tokens the rule
keeps.  Binary operator chains arrive flat and are grouped here by C precedence.
"""

from __future__ import annotations

from operator import itemgetter
from typing import Any, ClassVar

from lark import Token as _LarkToken
from lark import Transformer

from shadergen.frontend import ast
from shadergen.frontend.literals import bad_octal_digit, int_value, kept_as_written
from shadergen.util.diagnostics import CompileError, Diagnostic
from shadergen.util.source import SourceMap, Span

try:
    from lark_cython import Token as _CythonToken
except ImportError:  # the pure-Python parser works without it, only slower
    _CythonToken = _LarkToken

Token = (_LarkToken, _CythonToken)


# C precedence, loosest first; every binary operator is left-associative.
BINARY_PRECEDENCE: dict[str, int] = {
    "||": 1, "&&": 2, "|": 3, "^": 4, "&": 5,
    "==": 6, "!=": 6,
    "<": 7, ">": 7, "<=": 7, ">=": 7,
    "<<": 8, ">>": 8,
    "+": 9, "-": 9,
    "*": 10, "/": 10, "%": 10,
}


_KEPT_TOKEN_TYPES = frozenset({"IDENTIFIER", "TYPE_NAME"})


def _edge_offset(items: Any, last: bool) -> int | None:
    """Start of the first (or end of the last) positioned item, looking into nested lists."""
    return _first_start(items) if not last else _last_end(items)


def _first_start(items: Any) -> int | None:
    """Start of the first positioned item: a token, a node with a span, or a part on its
    way into a node; None, names and modifiers (plain strings) are skipped."""
    for item in items:
        kind = type(item)
        if kind is _CythonToken or kind is _LarkToken:
            return item.start_pos
        if item is None or kind is str:
            continue
        if kind is list or kind is tuple:
            found = _first_start(item)
            if found is not None:
                return found
            continue
        span = getattr(item, "span", None)
        if span is not None:
            return span.start
    return None


def _last_end(items: Any) -> int | None:
    """End of the last positioned item (see `_first_start`)."""
    for item in reversed(items):
        kind = type(item)
        if kind is _CythonToken or kind is _LarkToken:
            return item.end_pos
        if item is None or kind is str:
            continue
        if kind is list or kind is tuple:
            found = _last_end(item)
            if found is not None:
                return found
            continue
        span = getattr(item, "span", None)
        if span is not None:
            return span.end
    return None


def _through_args(start: int | None, children: list) -> Span | None:
    """The span of a call or constructor whose last child is its argument list, from
    `start` (its first child's, None where that has no position) to its last argument's
    end; where either is unknown, the search `AstBuilder._span` makes."""
    args = children[-1]
    last = args[-1].span if args else None
    if start is None or last is None:
        return AstBuilder._span(children)
    return Span(AstBuilder.source_map, start, last.end)


def _start(node: ast.Node) -> int | None:
    """Where `node` starts; None where it has no position."""
    return node.span.start if node.span is not None else None


def _token_span(token: Any) -> Span:
    return Span(AstBuilder.source_map, token.start_pos, token.end_pos)


def _token_bounds(children: list) -> Span:
    """The span of a rule that starts and ends with a token (a `!rule` in brackets)."""
    return Span(AstBuilder.source_map, children[0].start_pos, children[-1].end_pos)


def _is_empty(children: list) -> bool:
    """An optional `[item]` that was absent (Lark passes a single None placeholder)."""
    return len(children) == 1 and children[0] is None


def _strip(children: list) -> list:
    """Drop the keyword and punctuation tokens that a `!rule` keeps for its span."""
    return [c for c in children if not isinstance(c, Token) or c.type in _KEPT_TOKEN_TYPES]


class AstBuilder(Transformer):
    """Lark transformer: one callback per grammar rule, returning AST nodes.

    Lark's in-parser transformer gets no position metadata, so a node's span
    runs from its first to its last positioned child; rules that start or end
    with a keyword or bracket are `!rules` in the grammar so those tokens count.
    """

    source_map: ClassVar[SourceMap | None] = None

    @staticmethod
    def _span(children: list) -> Span | None:
        """From the first positioned child's start to the last one's end (see `_first_start`)."""
        start = _first_start(children)
        if start is None:
            return None
        end = _last_end(children)
        return Span(AstBuilder.source_map, start, end if end is not None else start)

    # ------------------------------------------------------------ translation unit

    def start(self, children):
        return ast.TranslationUnit(_flatten(children), self._span(children))

    def empty_decl(self, children):
        return None

    def pragma(self, children):
        return ast.Pragma(str(children[0]), self._span(children))

    # ------------------------------------------------------------ surface blocks

    def render_type_block(self, children):
        return ast.RenderTypeBlock([str(t) for t in _strip(children)], span=self._span(children))

    def tessellation_block(self, children):
        settings = [c for c in children if isinstance(c, ast.TessSetting)]
        return ast.TessellationBlock(settings, span=self._span(children))

    def tess_setting(self, children):
        key, value = (str(t) for t in children
                      if isinstance(t, Token) and t.type in ("IDENTIFIER", "FLOAT", "INT"))
        return ast.TessSetting(key, value, span=self._span(children))

    def keywords_block(self, children):
        sets: list[list[str]] = [[]]
        for token in children[2:]:
            text = str(token)
            if text == "}":
                break
            if text == ";":
                sets.append([])
            else:
                sets[-1].append(text)
        return ast.KeywordsBlock([s for s in sets if s], span=self._span(children))

    def shader_constant_block(self, children):
        return ast.ShaderConstantBlock(_strip(children), span=self._span(children))

    def texture_resource_block(self, children):
        return ast.TextureResourceBlock(_strip(children), span=self._span(children))

    # ------------------------------------------------------------ declarations

    def struct_decl(self, children):
        """A struct, or (`struct S { ... } s;`) the struct then a variable of its type."""
        name, *members, declarators = _strip(children)
        fields = [m for m in members if isinstance(m, ast.VarDecl)]
        methods = [m for m in members if isinstance(m, ast.FunctionDecl)]
        span = _token_bounds(children)
        if name is None:
            if declarators is None:  # `struct { ... };` declares nothing (glslang agrees)
                return None
            struct_name, name_span = f"__anonymous_{declarators[0].name}", span
        else:
            struct_name, name_span = str(name), _token_span(name)
        struct = ast.StructDecl(struct_name, fields, methods, span)
        if declarators is None:
            return struct
        return [struct, ast.VarDecl([], ast.TypeSpec(struct_name, span=name_span),
                                    declarators, span=span)]

    def typedef_struct(self, children):
        """`typedef struct [S] { ... } A, B;`: the struct (named S, else A), then typedefs."""
        name, *members = _strip(children)
        names = [m for m in members if isinstance(m, ast.Declarator)]
        fields = [m for m in members if isinstance(m, ast.VarDecl)]
        methods = [m for m in members if isinstance(m, ast.FunctionDecl)]
        span = _token_bounds(children)
        if name is None and not names[0].array_dims:
            struct_name, names = names[0].name, names[1:]
        else:
            struct_name = str(name) if name is not None else f"__anonymous_{names[0].name}"
        decls: list[ast.Node] = [ast.StructDecl(struct_name, fields, methods, span)]
        if names:
            decls.append(ast.TypedefDecl([], ast.TypeSpec(struct_name, span=span), names,
                                         span=span))
        return decls

    def typedef_decl(self, children):
        modifiers = [c for c in children if isinstance(c, str) and not isinstance(c, Token)]
        type_spec = next(c for c in children if isinstance(c, ast.TypeSpec))
        names = [c for c in children if isinstance(c, ast.Declarator)]
        return ast.TypedefDecl(modifiers, type_spec, names, span=self._span(children))

    def typedef_name(self, children):
        dims, _ = _dims_and_qualifiers(children[1:])
        return ast.Declarator(str(children[0]), dims, span=self._span(children))

    def buffer_decl(self, children):
        """A cbuffer; structs declared inside it come first, as global declarations."""
        attributes, children = _leading_attributes(children)
        kind, name, register, *members = children
        members = _flatten(members)
        structs = [m for m in members if isinstance(m, ast.StructDecl)]
        buffer = ast.BufferDecl(str(kind), str(name), register,
                                [m for m in members if not isinstance(m, ast.StructDecl)],
                                attributes, span=self._span(children))
        return [*structs, buffer] if structs else buffer

    def _var_decl(self, children):
        attributes, (*modifiers, type_spec, declarators) = _leading_attributes(children)
        # From the first attribute or the type (modifiers carry no position) to the last
        # declarator, as `_span` finds them.
        first = attributes[0] if attributes else type_spec
        return ast.VarDecl(modifiers, type_spec, declarators, attributes,
                           Span(AstBuilder.source_map, first.span.start,
                                     declarators[-1].span.end))

    global_decl = member_decl = _var_decl

    def field_decl(self, children):
        attributes, (*modifiers, type_spec, body) = _leading_attributes(children)
        if isinstance(body, _Method):
            name, params, qualifiers, block = body.parts
            return ast.FunctionDecl(attributes, modifiers, type_spec, str(name), params,
                                    qualifiers, block, self._span(children))
        return ast.VarDecl(modifiers, type_spec, body, attributes, self._span(children))

    # Rules that pass their children on as they are, or one of them: C callables, so the
    # parser makes no Python call for them.
    member_body = staticmethod(itemgetter(0))

    # A declaration or parameter the hand-written lexer built already (`declaration_node`,
    # `parameter_node`).
    built_declaration = built_parameter = staticmethod(itemgetter(0))

    def built_local_declaration(self, children):
        decl = children[0]
        return ast.DeclStmt(decl, decl.span)

    def built_initialized_local(self, children):
        """`T name = value, more...;` after the lexer's `T name =` (`declaration_head`)."""
        (type_spec, name, start, end), init, *more = children
        if init.span is not None:
            end = init.span.end
        declarators = [ast.Declarator(name, [], [], None, init, None,
                                      Span(AstBuilder.source_map, start, end)), *more]
        decl = ast.VarDecl([], type_spec, declarators, [],
                           Span(AstBuilder.source_map, type_spec.span.start,
                                     declarators[-1].span.end))
        return ast.DeclStmt(decl, decl.span)

    def method_body(self, children):
        return _Method(children)

    def local_decl(self, children):
        decl = self._var_decl(children)
        return ast.DeclStmt(decl, decl.span)

    declarator_list = staticmethod(list)

    def declarator(self, children):
        name = children[0]
        # The last child is the initial value, else the end is further back (`_last_end`).
        value = children[-1]
        end = value.span.end if value is not None and value.span is not None else None
        span = Span(AstBuilder.source_map, name.start_pos,
                    end if end is not None else _last_end(children))
        if len(children) == 4:  # `x`, `x = 1`, `x < ... >`: no sizes, no `: ...`
            state = children[1]
            return ast.Declarator(name.value, [], [], children[2], children[3],
                                  state.entries if state is not None else None, span)
        middle = children[1:-2]
        state = None
        for index, item in enumerate(middle):
            if isinstance(item, _SamplerState) or item is None:
                state = item.entries if item is not None else None
                middle = middle[:index] + middle[index + 1:]
                break
        dims, qualifiers = _dims_and_qualifiers(middle)
        return ast.Declarator(name.value, dims, qualifiers, children[-2], children[-1],
                              state, span)

    def sampler_state(self, children):
        return _SamplerState([c for c in children if isinstance(c, ast.SamplerStateEntry)])

    def sampler_state_entry(self, children):
        name, _, value = children
        return ast.SamplerStateEntry(str(name), value, span=self._span(children))

    def array_dim(self, children):
        return _Dim(children[0], children[0] and children[0].span)

    def semantic(self, children):
        token = children[0]
        return ast.Semantic(token.value, Span(AstBuilder.source_map, token.start_pos,
                                                   token.end_pos))

    def register(self, children):
        return ast.Register([t.value for t in children], _token_bounds(children))

    def packoffset(self, children):
        register, component = children
        return ast.PackOffset(str(register), str(component) if component else None,
                              self._span(children))

    annotations = staticmethod(list)

    def annotation(self, children):
        type_spec, name, _, value = children
        return ast.Annotation(type_spec, str(name), value, span=self._span(children))

    initializer = staticmethod(itemgetter(-1))

    def init_list(self, children):
        items = [] if _is_empty(children) else children
        return ast.InitList(items, self._span(children))

    def modifier(self, children):
        return str(children[0])

    interp_modifier = param_modifier = buffer_kind = modifier

    def type_spec(self, children):
        if len(children) == 1:
            token = children[0]
            return ast.TypeSpec(token.value, [], [], Span(AstBuilder.source_map, token.start_pos,
                                                       token.end_pos))
        name, *args = children
        modifiers = [a[0] for a in args]
        return ast.TypeSpec(str(name), [a[1] for a in args], modifiers if any(modifiers) else [],
                            span=self._span(children))

    def template_arg(self, children):
        *modifiers, type_spec = children
        return (modifiers, type_spec)

    def template_int(self, children):
        return ([], int_value(str(children[0])))

    # ------------------------------------------------------------ functions

    def function_decl(self, children):
        index = 0
        attributes: list[ast.Attribute] = []
        while isinstance(children[index], ast.Attribute):
            attributes.append(children[index])
            index += 1
        modifiers: list[str] = []
        while isinstance(children[index], str) and not isinstance(children[index], Token):
            modifiers.append(children[index])
            index += 1
        return_type, name, params, *qualifiers, body = children[index:]
        # From the first attribute or the return type to the body (`_span` where none).
        first = (attributes[0] if attributes else return_type).span
        if body is None or first is None or body.span is None:
            span = self._span(children)
        else:
            span = Span(AstBuilder.source_map, first.start, body.span.end)
        return ast.FunctionDecl(attributes, modifiers, return_type, str(name), params,
                                qualifiers, body, span)

    def param_list(self, children):
        return [] if _is_empty(children) else children

    def void_params(self, children):
        (type_spec,) = children
        if type_spec.name != "void" or type_spec.args:
            raise CompileError(Diagnostic.error(
                f"expected a parameter name after '{type_spec.name}'", type_spec.span))
        return []

    def param(self, children):
        attributes, rest = _leading_attributes(children)
        index = 0
        while not isinstance(rest[index], ast.TypeSpec):
            index += 1
        dims, qualifiers = _dims_and_qualifiers(rest[index + 2:-1])
        return ast.Param(rest[:index], rest[index], str(rest[index + 1]), dims,
                         qualifiers, rest[-1], attributes, self._span(children))

    def attribute(self, children):
        name, args = _strip(children)
        return ast.Attribute(str(name), args, _token_bounds(children))

    def scoped_attribute(self, children):
        scope, name, args = _strip(children)
        return ast.Attribute(f"{scope}::{name}", args, _token_bounds(children))

    def attribute_args(self, children):
        return [] if _is_empty(children) else children

    def no_body(self, children):
        return None

    # ------------------------------------------------------------ statements

    def block(self, children):
        stmts = [ast.DeclStmt(s, s.span) if isinstance(s, ast.VarDecl) else s
                 for s in _flatten(_strip(children))]
        return ast.Block(stmts, _token_bounds(children))

    def expr_stmt(self, children):
        expr = children[0]
        return ast.ExprStmt(expr, expr.span)

    def empty_stmt(self, children):
        return ast.EmptyStmt(span=self._span(children))

    def _split_attributes(self, children: list) -> tuple[list[ast.Attribute], list]:
        index = 0
        while index < len(children) and isinstance(children[index], ast.Attribute):
            index += 1
        return children[:index], children[index:]

    def if_stmt(self, children):
        attributes, (cond, then, *rest) = self._split_attributes(_strip(children))
        return ast.If(attributes, cond, then, rest[0] if rest else None, self._span(children))

    def for_stmt(self, children):
        attributes, (init, cond, step, body) = self._split_attributes(_strip(children))
        return ast.For(attributes, init, cond, step, body, self._span(children))

    def for_init(self, children):
        if all(c is None for c in children):
            return None
        if len(children) == 1 and isinstance(children[0], ast.Expr):
            return children[0]
        return self._var_decl(children)

    def while_stmt(self, children):
        attributes, (cond, body) = self._split_attributes(_strip(children))
        return ast.While(attributes, cond, body, self._span(children))

    def do_stmt(self, children):
        attributes, (body, cond) = self._split_attributes(_strip(children))
        return ast.DoWhile(attributes, body, cond, self._span(children))

    def switch_stmt(self, children):
        attributes, (expr, *cases) = self._split_attributes(_strip(children))
        return ast.Switch(attributes, expr, cases, self._span(children))

    def switch_case(self, children):
        labels = [c.label for c in children if isinstance(c, _Label)]
        body = [c for c in children if not isinstance(c, _Label)]
        start = children[0].start
        return ast.Case(labels, body, Span(AstBuilder.source_map, start,
                                                _edge_offset(body, last=True) or children[0].end))

    def case_label(self, children):
        return _Label(_strip(children)[0], children[0].start_pos, children[-1].end_pos)

    def default_label(self, children):
        return _Label(None, children[0].start_pos, children[-1].end_pos)

    def break_stmt(self, children):
        return ast.Break(span=self._span(children))

    def continue_stmt(self, children):
        return ast.Continue(span=self._span(children))

    def return_stmt(self, children):
        return ast.Return(children[1], _token_bounds(children))

    def discard_stmt(self, children):
        return ast.Discard(span=self._span(children))

    # ------------------------------------------------------------ expressions

    def comma(self, children):
        return ast.Comma(children, self._span(children))

    def ternary_op(self, children):
        return _Ternary(children[0])

    def operator_chain(self, children):
        """Group `a op b op c ...` by C precedence (operator-precedence parsing).

        Binary operators are left-associative; `?:` and assignments are
        right-associative and bind loosest, as in C.
        """
        if len(children) == 3:  # one operator (most chains: `x = y`, `a * b`)
            return _combine(children[1], children[0], children[2])
        operands = [children[0]]
        pending: list[tuple[int, Any]] = []
        for index in range(1, len(children), 2):
            op = children[index]
            precedence, right_assoc = _operator_precedence(op)
            while pending and (pending[-1][0] > precedence
                               or (pending[-1][0] == precedence and not right_assoc)):
                _reduce(operands, pending.pop()[1])
            pending.append((precedence, op))
            operands.append(children[index + 1])
        while pending:
            _reduce(operands, pending.pop()[1])
        return operands[0]

    def prefix(self, children):
        op, operand = children
        return ast.Unary(str(op), operand, self._span(children))

    def cast(self, children):
        dims, _ = _dims_and_qualifiers(children[1:-1])
        return ast.Cast(children[0], dims, children[-1], self._span(children))

    def member(self, children):
        obj, name = children
        span = Span(AstBuilder.source_map, obj.span.start, name.end_pos) if obj.span else None
        return ast.Member(obj, name.value, span)

    def method_call(self, children):
        obj, name, args = children
        return ast.MethodCall(obj, str(name), args, _through_args(_start(obj), children))

    def index(self, children):
        obj, index = children
        if obj.span is None or index.span is None:
            return ast.Index(obj, index, span=self._span(children))
        return ast.Index(obj, index, Span(AstBuilder.source_map, obj.span.start,
                                               index.span.end))

    def postfix_op(self, children):
        operand, op = children
        return ast.Postfix(str(op), operand, self._span(children))

    def call(self, children):
        name, args = children
        return ast.Call(name.value, args, _through_args(name.start_pos, children))

    def scoped_call(self, children):
        """`Struct::method(args)`: a static member function, named with its struct."""
        owner, name, args = children
        return ast.Call(f"{owner}::{name}", args, self._span(children))

    def construct(self, children):
        type_spec, args = children
        return ast.Construct(type_spec, args, _through_args(_start(type_spec), children))

    def args(self, children):
        return [] if _is_empty(children) else children

    def name(self, children):
        token = children[0]
        return ast.Identifier(token.value, Span(AstBuilder.source_map, token.start_pos,
                                                     token.end_pos))

    def _literal(kind: str):  # noqa: N805 - a factory used at class-creation time
        def build(self, children):
            token = children[0]
            return ast.Literal(kind, token.value, Span(AstBuilder.source_map,
                                                            token.start_pos, token.end_pos))
        return build

    def int_literal(self, children):
        token = children[0]
        text = token.value
        span = Span(AstBuilder.source_map, token.start_pos, token.end_pos)
        if kept_as_written(text):
            return ast.Literal("int", text, span)
        if text[:2] in ("0b", "0B"):  # binary, which HLSL printers and GLSL lack: as hex
            digits = text[2:].rstrip("uUlL")
            text = hex(int(digits, 2)) + text[2 + len(digits):]
        elif (bad := bad_octal_digit(text)) is not None:
            raise CompileError(Diagnostic.error(
                f"invalid digit '{bad}' in the octal literal '{text}' (a leading 0 makes "
                "an integer octal)", span))
        return ast.Literal("int", text, span)

    float_literal = _literal("float")
    bool_literal = _literal("bool")

    def string_literal(self, children):
        """Adjacent string literals are one string, as in C: `"a" "b"` is `"ab"`."""
        if len(children) == 1:
            token = children[0]
            return ast.Literal("string", str(token), _token_span(token))
        text = '"' + "".join(str(token)[1:-1] for token in children) + '"'
        return ast.Literal("string", text, self._span(children))


# The nodes of the member chains `a.b.c` the hand-written lexer builds itself (`lexer.py`),
# as the reductions of `name` and `member` would build them.

def name_node(name: str, start: int, end: int) -> ast.Identifier:
    return ast.Identifier(name, Span(AstBuilder.source_map, start, end))


def member_node(obj: ast.Expr, name: str, end: int) -> ast.Member:
    return ast.Member(obj, name, Span(AstBuilder.source_map, obj.span.start, end))


def declaration_node(type_name: str, type_start: int, type_end: int, name: str,
                     name_start: int, name_end: int, semantic: str | None,
                     semantic_start: int, semantic_end: int) -> ast.VarDecl:
    """`type_name name;` or `type_name name : semantic;` as the reductions of `type_spec`,
    `declarator`, `semantic` and a declaration rule would build it (the lexer builds it)."""
    source_map = AstBuilder.source_map
    type_spec, qualifiers, end = _typed_name(type_name, type_start, type_end, name_end,
                                             semantic, semantic_start, semantic_end)
    declarator = ast.Declarator(name, [], qualifiers, None, None, None,
                                Span(source_map, name_start, end))
    return ast.VarDecl([], type_spec, [declarator], [], Span(source_map, type_start, end))


def parameter_node(type_name: str, type_start: int, type_end: int, name: str,
                   name_start: int, name_end: int, semantic: str | None, semantic_start: int,
                   semantic_end: int) -> ast.Param:
    """The parameter `type_name name` or `type_name name : semantic` as the reductions of
    `type_spec`, `semantic` and `param` would build it (the lexer builds it)."""
    type_spec, qualifiers, end = _typed_name(type_name, type_start, type_end, name_end,
                                             semantic, semantic_start, semantic_end)
    return ast.Param([], type_spec, name, [], qualifiers, None, [],
                     Span(AstBuilder.source_map, type_start, end))


def _typed_name(type_name: str, type_start: int, type_end: int, name_end: int,
                semantic: str | None, semantic_start: int, semantic_end: int
                ) -> tuple[ast.TypeSpec, list, int]:
    """A lexer-built declaration's or parameter's type node, its qualifiers (the semantic,
    if any) and where it ends."""
    source_map = AstBuilder.source_map
    type_spec = ast.TypeSpec(type_name, [], [], Span(source_map, type_start, type_end))
    if semantic is None:
        return type_spec, [], name_end
    return type_spec, [ast.Semantic(semantic, Span(source_map, semantic_start,
                                                         semantic_end))], semantic_end


def declaration_head(type_name: str, type_start: int, type_end: int, name: str,
                     name_start: int, name_end: int) -> tuple:
    """`type_name name =`: the type's node, the name and where it is, on their way into
    `built_initialized_local` (the lexer builds it)."""
    return (ast.TypeSpec(type_name, [], [], Span(AstBuilder.source_map, type_start, type_end)),
            name, name_start, name_end)


_ASSIGN_PRECEDENCE = -1
_TERNARY_PRECEDENCE = 0


class _Ternary:
    """The `? then :` part of a conditional, standing as one operator in a chain."""

    __slots__ = ("then",)

    def __init__(self, then: ast.Expr) -> None:
        self.then = then


def _operator_precedence(op: Any) -> tuple[int, bool]:
    """(precedence, right-associative) of one operator of a chain."""
    if isinstance(op, _Ternary):
        return _TERNARY_PRECEDENCE, True
    if op.type == "ASSIGN_OP" or op.type == "EQUAL":
        return _ASSIGN_PRECEDENCE, True
    return BINARY_PRECEDENCE[op.value], False


def _reduce(operands: list[ast.Expr], op: Any) -> None:
    right = operands.pop()
    operands[-1] = _combine(op, operands[-1], right)


def _combine(op: Any, left: ast.Expr, right: ast.Expr) -> ast.Expr:
    span = left.span
    other = right.span
    if span is None:
        span = other
    elif other is not None:
        # The two spans' union; comparisons cost less than calls of min and max.
        start = span.start if span.start <= other.start else other.start
        end = span.end if span.end >= other.end else other.end
        span = Span(span.source_map or other.source_map, start, end)
    if isinstance(op, _Ternary):
        return ast.Conditional(left, op.then, right, span)
    if op.type in ("ASSIGN_OP", "EQUAL"):
        if not _is_unary_level(left):
            raise CompileError(Diagnostic.error(
                f"expression is not assignable (use parentheses?) before '{op.value}'", left.span))
        return ast.Assign(op.value, left, right, span)
    return ast.Binary(op.value, left, right, span)


_NOT_UNARY = (ast.Binary, ast.Conditional, ast.Assign, ast.Comma)


def _is_unary_level(expr: ast.Expr) -> bool:
    """C's grammar only puts a unary expression left of `=`; `a + b = c` is a syntax error."""
    return not isinstance(expr, _NOT_UNARY)


class _Method:
    """The part of a member function after its return type, on its way into a FunctionDecl."""

    __slots__ = ("parts",)

    def __init__(self, children: list) -> None:
        name, params, *qualifiers, body = children
        self.parts = (name, params, qualifiers, body)


class _Dim:
    """One `[size]` (or `[]`) of a declarator, on its way into the node's `array_dims`."""

    __slots__ = ("size", "span")

    def __init__(self, size: ast.Expr | None, span: Span | None) -> None:
        self.size = size
        self.span = span


def _dims_and_qualifiers(items: list) -> tuple[list, list]:
    """Split a declarator's middle children into array sizes and `: ...` qualifiers."""
    if not items:
        return [], []
    dims = [item.size for item in items if isinstance(item, _Dim)]
    return dims, [item for item in items if not isinstance(item, _Dim)]


class _SamplerState:
    """An FX sampler state block on its way into its declarator."""

    __slots__ = ("entries",)

    def __init__(self, entries: list[ast.SamplerStateEntry]) -> None:
        self.entries = entries


def _leading_attributes(children: list) -> tuple[list[ast.Attribute], list]:
    """Split a declaration's leading attributes from the rest of its children."""
    if not children or not isinstance(children[0], ast.Attribute):
        return [], children
    index = 0
    while index < len(children) and isinstance(children[index], ast.Attribute):
        index += 1
    return children[:index], children[index:]


def _flatten(items: list) -> list:
    """Declarations, with the lists some rules return (a struct and its variable) spread
    out and the empty declarations (`;` at top level, None) dropped."""
    if not any(item is None or isinstance(item, list) for item in items):
        return items
    flat: list = []
    for item in items:
        if isinstance(item, list):
            flat.extend(item)
        elif item is not None:
            flat.append(item)
    return flat


class _Label:
    """A `case` or `default` label on its way into an `ast.Case`."""

    __slots__ = ("label", "start", "end")

    def __init__(self, label: ast.Expr | None, start: int, end: int) -> None:
        self.label = label
        self.start = start
        self.end = end
