// Surface-dialect blocks, each form once: RenderType with a type and an option (with the
// trailing ';'), ShaderConstant with both annotation forms, defaults and an array (without
// the trailing ';'), TextureResource with several resource types (with the trailing ';').
// surface_blocks_no_semicolon.surf.hlsl has the opposite choices.
RenderType { alphatest; twosided; };

ShaderConstant
{
    float  glossiness : ui_slider_0_255_Glossiness;
    float3 tint       : ui_color_Tint;
    bool   useFog     : ui_checkbox_Fog;
    float  cutoff <string UIName = "Cutoff"; float UIMin = 0; float UIMax = 1;> = 0.5;
    float4 params[2];
}

TextureResource { Texture2D diffuseTex; Texture2D<float4> normalTex; TextureCube envTex; };

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    return output;
}
