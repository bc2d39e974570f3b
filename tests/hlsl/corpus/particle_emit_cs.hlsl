// glslang: -S comp -e main -DTHREADS=64
// Particle emission + simulation: RWStructuredBuffer of nested structs, a
// RWByteAddressBuffer counter block (Load2/Store4), Interlocked ops on groupshared and on
// RW resources, and an [unroll] loop whose index is used after the loop (legacy scope).

#ifndef THREADS
#define THREADS 32
#endif

struct Kinematics
{
    float3 position;
    float  age;
    float3 velocity;
    float  lifetime;
};

struct Particle
{
    Kinematics k;
    uint       color;     // RGBA8
    float      size;
    float2     pad;
};

cbuffer SimParams : register(b0)
{
    float  dt;
    float3 gravity;
    uint   emitCount;
    uint   maxParticles;
    float2 sizeRange;
    float4 emitterPos;
};

RWStructuredBuffer<Particle> particles : register(u0);
RWByteAddressBuffer          counters  : register(u1);
StructuredBuffer<float4>     noise     : register(t0);

groupshared uint gsAlive;
groupshared uint gsMaxAge;

uint packColor(float4 c)
{
    uint4 u = uint4(saturate(c) * 255.0f + 0.5f);
    return u.r | (u.g << 8) | (u.b << 16) | (u.a << 24);
}

void integrate(inout Kinematics k, float step)
{
    k.velocity += gravity * step;
    k.position += k.velocity * step;
    k.age += step;
}

[numthreads(THREADS, 1, 1)]
void main(uint3 dtid : SV_DispatchThreadID, uint gi : SV_GroupIndex)
{
    if (gi == 0)
    {
        gsAlive = 0;
        gsMaxAge = 0;
    }
    GroupMemoryBarrierWithGroupSync();

    uint idx = dtid.x;
    if (idx >= maxParticles)
        return;

    Particle p = particles[idx];
    if (p.k.age >= p.k.lifetime)
    {
        uint slot;
        counters.InterlockedAdd(0, 1u, slot);
        if (slot < emitCount)
        {
            float4 n = noise[(idx + slot) & 255];
            p = (Particle)0;
            p.k.position = emitterPos.xyz + n.xyz;
            p.k.velocity = n.wzy * 2 - 1;
            p.k.lifetime = 1 + n.x * 3;
            p.size = lerp(sizeRange.x, sizeRange.y, n.y);
            p.color = packColor(float4(n.xyz, 1));
        }
    }

    int sub;
    [unroll] for (sub = 0; sub < 2; sub++)
        integrate(p.k, dt * 0.5f);

    bool alive = p.k.age < p.k.lifetime;
    if (alive)
    {
        InterlockedAdd(gsAlive, 1);
        InterlockedMax(gsMaxAge, asuint(p.k.age));
    }
    particles[idx] = p;
    GroupMemoryBarrierWithGroupSync();

    if (gi == 0)
    {
        uint2 prev = counters.Load2(8);
        uint original;
        counters.InterlockedAdd(4, gsAlive, original);
        counters.Store4(16, uint4(prev.x + gsAlive, max(prev.y, gsMaxAge), original, sub));
    }
}
