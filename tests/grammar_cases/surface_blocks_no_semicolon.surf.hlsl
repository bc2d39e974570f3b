// Surface-dialect blocks with the other trailing-';' choices from surface_blocks.surf.hlsl:
// RenderType without it (multi-line, one option), ShaderConstant with it, TextureResource
// without it; then ordinary HLSL declarations after the blocks.
RenderType
{
    transparent;
}

ShaderConstant { float2 uvScale : ui_slider_1_16_UVScale; float opacity : ui_slider_0_1_Opacity; };

TextureResource
{
    Texture2DArray layers;
    Texture3D<float> volumeTex;
}

static const float kEps = 1e-4f;
struct Helper { float a; };

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.alpha = opacity;
    return output;
}
