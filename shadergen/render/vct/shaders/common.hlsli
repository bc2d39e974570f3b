// Shared by the voxel cone tracing compute passes: row-vector matrix products on
// matrices held as four float4 rows (every cbuffer member is a float4, so HLSL and std140
// packing agree), and the volume's addressing.

float4 mulRows(float4 v, float4 r0, float4 r1, float4 r2, float4 r3)
{
    return v.x * r0 + v.y * r1 + v.z * r2 + v.w * r3;
}

// Unpack one RGBA8 voxel of the voxelize pass (x in the low byte); w counts fragments.
float4 unpackVoxel(uint value)
{
    return float4(value & 255u, (value >> 8) & 255u, (value >> 16) & 255u, value >> 24) / 255.0f;
}
