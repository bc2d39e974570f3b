// Tessellated displacement: the hull shader passes control points on and picks edge
// factors per edge, patch and cbuffer, and a bend from its InputPatch; the domain shader
// interpolates, bends the surface along a patch constant and displaces it by a bump.
cbuffer Tessellation : register(b0)
{
    float4 factors;
    float amplitude;
};

struct ControlPoint
{
    float4 position : SV_Position;
    float2 uv : TEXCOORD0;
    float3 normal : NORMAL;
};

struct PatchConstants
{
    float edges[3] : SV_TessFactor;
    float inside : SV_InsideTessFactor;
    float3 bend : BEND;
};

// Integer factors from the edge, the patch and the cbuffer (a factor computed with floor
// from positions could land on either side of an integer once a compiler fuses a * b + c).
float edge_factor(uint edge, uint patch_id)
{
    return 1.0f + (edge + patch_id + (uint)(abs(factors.x) * 3.0f)) % 4;
}

// (An OutputPatch here would be translated too -- it reads the hull's own outputs -- but
// glslang 13.1 fills it with undefined values, so it has no oracle.)
PatchConstants constants(InputPatch<ControlPoint, 3> points, uint id : SV_PrimitiveID)
{
    PatchConstants result;
    [unroll]
    for (int i = 0; i < 3; ++i)
        result.edges[i] = edge_factor(i, id);
    result.inside = max(result.edges[0], max(result.edges[1], result.edges[2]));
    result.bend = normalize(points[0].normal + points[1].normal + points[2].normal) * (id + 1);
    return result;
}

[domain("tri")]
[partitioning("integer")]
[outputtopology("triangle_ccw")]
[outputcontrolpoints(3)]
[patchconstantfunc("constants")]
[maxtessfactor(16.0)]
ControlPoint hull(InputPatch<ControlPoint, 3> patch, uint i : SV_OutputControlPointID)
{
    ControlPoint cp = patch[i];
    cp.position.xy *= 0.9f;
    return cp;
}

[domain("tri")]
ControlPoint domain(PatchConstants pc, float3 uvw : SV_DomainLocation,
                    const OutputPatch<ControlPoint, 3> points)
{
    ControlPoint result;
    result.position = points[0].position * uvw.x + points[1].position * uvw.y +
        points[2].position * uvw.z;
    result.uv = points[0].uv * uvw.x + points[1].uv * uvw.y + points[2].uv * uvw.z;
    result.normal = normalize(pc.bend + float3(0.0f, 0.0f, 1.0f));
    float wave = amplitude * uvw.x * uvw.y * uvw.z * 27.0f;
    result.position.xyz += result.normal * wave * 0.1f;
    result.position.z = saturate(result.position.z * 0.5f + 0.25f);
    return result;
}
