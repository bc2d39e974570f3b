// Attributes on functions, loops, branches and switches (SM5 syntax).
RWTexture2D<float4> output;
Texture2D<float4> input;

[RootSignature("RootFlags(0), DescriptorTable(UAV(u0), SRV(t0))")]
[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float4 acc = 0;
    [unroll(4)] for (int i = 0; i < 4; ++i) acc += input[id.xy + uint2(i, 0)];
    [unroll] for (int j = 0; j < 2; ++j) acc *= 0.5f;
    [loop] for (uint k = 0; k < id.x; ++k) acc.x += 1;
    [fastopt] while (acc.y < 1) acc.y += 0.25f;
    [allow_uav_condition] do { acc.z += 1; } while (acc.z < output[id.xy].z);
    [branch] if (acc.x > 1) acc.x = 1; else acc.x = 0;
    [flatten] if (acc.y > 1) { acc.y = 1; }
    [forcecase] switch (id.x & 3) { case 0: acc.w = 0; break; default: acc.w = 1; break; }
    [call] switch (id.y & 1) { case 0: acc.w += 1; break; default: break; }
    output[id.xy] = acc;
}

[earlydepthstencil]
float4 psMain(float4 p : SV_Position) : SV_Target { return p; }

