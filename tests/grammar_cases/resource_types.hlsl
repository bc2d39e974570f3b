// Every SM5 resource type as a global, with and without template arguments.
struct MyStruct { float3 p; uint id; };

Texture1D t1;                       Texture1D<float4> t1f;
Texture1DArray t1a;                 Texture1DArray<float2> t1af;
Texture2D t2;                       Texture2D<float4> t2f;
Texture2DArray<uint> t2a;           Texture3D<float4> t3;
TextureCube tc;                     TextureCubeArray<float4> tca;
Texture2DMS<float4> t2ms;           Texture2DMS<float4, 4> t2ms4;
Texture2DMSArray<float, 8> t2msa;
Buffer<float4> buf;                 Buffer<uint2> bufu;
StructuredBuffer<MyStruct> sb;      ByteAddressBuffer bab;
RWTexture1D<float> rw1;             RWTexture1DArray<float2> rw1a;
RWTexture2D<uint> rw2;              RWTexture2D<float4> rw2f;
RWTexture2DArray<float4> rw2a;      RWTexture3D<unorm float4> rw3;
RWBuffer<int> rwb;                  RWStructuredBuffer<MyStruct> rwsb;
RWByteAddressBuffer rwbab;
AppendStructuredBuffer<MyStruct> asb;
ConsumeStructuredBuffer<MyStruct> csb;
SamplerState ss;                    SamplerComparisonState scs;
sampler legacySampler;
vector<float, 3> v3;                matrix<float, 4, 4> m44;
vector<int, 2> vi2;                 matrix<half, 2, 3> mh23;
