// tbuffer blocks: with register(t#), with packoffset, without register.
struct Bone { float4x3 m; };

tbuffer Skinning : register(t3)
{
    float4x3 bones[128];
    Bone     rootBone;
};

tbuffer Params : register(t4)
{
    float4 scaleBias : packoffset(c0);
    uint   count     : packoffset(c1.x);
}

tbuffer Plain
{
    float3 wind;
    float  gust;
};
