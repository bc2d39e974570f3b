"""Source text to syntax tree: preprocessor, Lark parser, AST and its builder, the HLSL printer."""
