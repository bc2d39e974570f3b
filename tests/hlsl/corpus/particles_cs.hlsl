// glslang: -S comp -e main -I include
// GPU particle update: a RWStructuredBuffer of particles integrated with forces from a
// Buffer<float4> of attractors and simulation constants in a tbuffer; dead particles'
// indices are appended to a free list (AppendStructuredBuffer), live ones to a draw list.
#include "common.hlsli"

#define MAX_ATTRACTORS 8
#define FLAG_ALIVE     BIT(0)
#define FLAG_COLLIDES  BIT(1)

struct Particle
{
    float3 position;
    float  age;
    float3 velocity;
    float  lifetime;
    uint   color;       // RGBA8
    uint   flags;
    float2 size;        // start, end
};

tbuffer SimulationParams : register(t1)
{
    float3 gravity;
    float  deltaTime;
    float  drag;
    float  groundHeight;
    float  restitution;
    uint   attractorCount;
    uint   particleCount;
};

RWStructuredBuffer<Particle>     particles  : register(u0);
AppendStructuredBuffer<uint>     deadList   : register(u1);
AppendStructuredBuffer<uint>     drawList   : register(u2);
Buffer<float4>                   attractors : register(t0);   // xyz = position, w = strength

float3 attractorForce(float3 p)
{
    float3 f = 0.0f;
    [loop]
    for (uint i = 0; i < min(attractorCount, MAX_ATTRACTORS); ++i)
    {
        float4 a = attractors[i];
        float3 d = a.xyz - p;
        float r2 = dot(d, d) + 0.01f;
        f += d * (a.w * rsqrt(r2) / r2);
    }
    return f;
}

void collideGround(inout Particle p)
{
    if ((p.flags & FLAG_COLLIDES) == 0 || p.position.y > groundHeight)
        return;
    p.position.y = groundHeight;
    p.velocity.y = -p.velocity.y * restitution;
    p.velocity.xz *= 0.9f;
}

[numthreads(64, 1, 1)]
void main(uint3 dtid : SV_DispatchThreadID)
{
    uint index = dtid.x;
    if (index >= particleCount)
        return;

    Particle p = particles[index];
    if ((p.flags & FLAG_ALIVE) == 0)
        return;

    p.age += deltaTime;
    if (p.age >= p.lifetime)
    {
        p.flags &= ~FLAG_ALIVE;
        particles[index] = p;
        deadList.Append(index);
        return;
    }

    float3 accel = gravity + attractorForce(p.position) - p.velocity * drag;
    p.velocity += accel * deltaTime;           // semi-implicit Euler
    p.position += p.velocity * deltaTime;
    collideGround(p);

    // Fade alpha (top byte) over the last 20% of the lifetime.
    float t = p.age / p.lifetime;
    uint alpha = (uint)(saturate((1.0f - t) * 5.0f) * 255.0f);
    p.color = (p.color & 0x00FFFFFFu) | (alpha << 24);

    particles[index] = p;
    drawList.Append(index);
}
