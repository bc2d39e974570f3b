// Resources the forward pass offers (registers reserved for passes: b4-b7, t64-t127,
// s12-s15, u4-u7).  One directional light plus a constant ambient term.
cbuffer Lighting : register(b4)
{
    float3 lightDirection;  // world space, pointing towards the light
    float3 lightColor;
    float3 ambientColor;
};
