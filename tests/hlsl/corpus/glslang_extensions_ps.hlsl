// glslang: -S frag -e PS
// What glslang's HLSL front end accepts beyond fxc and this project reads too: binary
// integer literals (kept in the tree as hex) and anonymous structs with a variable
// (named `__anonymous_<variable>`), at top level and in a function; an anonymous struct
// with no variable declares nothing.
struct { float4 tint; uint mask; } material;
struct { float unused; };

static const uint kBits = 0b0101u;

cbuffer Frame : register(b0)
{
    float4 scale;
};

float4 PS(float4 position : SV_Position) : SV_Target
{
    struct { float x; int y; } local;
    local.x = position.x * 0.5;
    local.y = 0b11;
    uint g = position.y > 0.0 ? 0b010101u : 0B1u;
    return material.tint * scale + local.x + local.y + (g & kBits) + material.mask;
}
