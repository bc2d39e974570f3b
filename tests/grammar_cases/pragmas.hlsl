// Top-level #pragma lines between declarations (they survive preprocessing).
#pragma pack_matrix(row_major)
#pragma warning(disable: 3206)
#pragma warning(disable : 3571 4000)
#pragma warning(push)
#pragma warning(pop)
#pragma message("building pragmas.hlsl")

cbuffer C { float4x4 m; };
#pragma pack_matrix(column_major)
float4 main(float4 p : POSITION) : SV_Position { return mul(p, m); }
