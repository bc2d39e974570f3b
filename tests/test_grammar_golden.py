"""Every grammar case parses to the reviewed AST dump in its `.ast` golden file."""

from __future__ import annotations

import pytest
from conftest import GRAMMAR_CASES

from shadergen import parse
from shadergen.frontend.ast import dump

CASES = sorted(p for p in GRAMMAR_CASES.iterdir() if p.suffix == ".hlsl")


@pytest.mark.parametrize("path", CASES, ids=[p.name for p in CASES])
def test_ast_matches_golden(path, golden):
    tree = parse(path, include_dirs=[GRAMMAR_CASES])
    golden.check(path.with_suffix(".ast"), dump(tree))


def test_every_rule_of_the_grammar_is_exercised():
    """Each named rule or alias of hlsl.lark builds at least one node somewhere in the cases."""
    from shadergen.frontend.ast import walk

    seen: set[str] = set()
    for path in CASES:
        seen |= {type(n).__name__ for n in walk(parse(path, include_dirs=[GRAMMAR_CASES]))}
    expected = {
        "TranslationUnit", "StructDecl", "TypedefDecl", "BufferDecl", "FunctionDecl", "VarDecl",
        "Pragma", "RenderTypeBlock", "ShaderConstantBlock", "TextureResourceBlock", "TypeSpec",
        "Semantic", "Register", "PackOffset", "Annotation", "InitList", "Declarator",
        "Attribute", "Param", "Block", "DeclStmt", "ExprStmt", "EmptyStmt", "If", "For",
        "While", "DoWhile", "Switch", "Case", "Break", "Continue", "Return", "Discard",
        "Identifier", "Literal", "Binary", "Unary", "Postfix", "Assign", "Conditional", "Comma",
        "Call", "Construct", "Cast", "Member", "Index", "MethodCall", "SamplerStateEntry",
    }
    assert expected <= seen, f"no grammar case builds: {sorted(expected - seen)}"
