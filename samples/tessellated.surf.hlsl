// tessellated.surf.hlsl — hull and domain stages from a surface: tessFunc picks the
// factors, vtxFunc displaces every tessellated vertex along its normal.
// Shows: tessFunc with edge factors from each edge's world-space length (so both
// triangles sharing an edge agree and the mesh stays crack-free, and every pass --
// the camera's and the shadow map's -- tessellates alike: a factor from the distance
// to `cameraPos` would give the shadow map, drawn from the light, other triangles than
// the view), the Tessellation block (fractional_odd partitioning, a little Phong
// smoothing), and a vtxFunc that reads a height texture with SampleLevel -- the same
// vtxFunc displaces in every pass, the depth (shadow) pass included.

RenderType { opaque; }

Tessellation
{
    partitioning = fractional_odd;
    phong = 0.25;
};

ShaderConstant
{
    float  glossiness   : ui_slider_0_255_Glossiness;
    float3 tint         : ui_color_Tint;
    float  displacement <string UIName = "Displacement"; float UIMin = 0.0; float UIMax = 0.5;> = 0.1;
    float  detail       <string UIName = "Segments per Unit"; float UIMin = 0.0; float UIMax = 64.0;> = 16.0;
};

TextureResource
{
    Texture2D heightTex;
    Texture2D diffuseTex;
};

float edgeFactor(float3 a, float3 b)
{
    float3 edge = mul(float4(b - a, 0.0f), world).xyz;
    return length(edge) * detail;
}

TESS_FUNC_OUTPUT tessFunc(TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)
{
    TESS_FUNC_OUTPUT output;
    output.edge = float3(edgeFactor(v1.position, v2.position),
                         edgeFactor(v2.position, v0.position),
                         edgeFactor(v0.position, v1.position));
    output.inside = (output.edge.x + output.edge.y + output.edge.z) / 3.0f;
    return output;
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float h = heightTex.SampleLevel(samplerLinear, input.uv0, 0).r * displacement;
    float3 p = input.position + normalize(input.normal) * h;
    output.position = mul(float4(p, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.uv0 = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = normalize(input.normal);
    output.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb * tint;
    output.glossiness = glossiness;
    return output;
}
