// Anisotropic (6-direction) mip-maps: what a cone travelling along +x, -x, +y, -y, +z or
// -z sees of a 2x2x2 block.  Along the direction the two children of each column are
// composited front to back (the one the cone meets first in front), and the four
// columns are averaged.  Directions are numbered 0..5 = +x, -x, +y, -y, +z, -z.

float4 composite(float4 near, float4 far)
{
    return near + (1.0f - near.a) * far;
}

// The child at `along` (0 or 1) along `axis` and (a, b) across it.
int3 child(int axis, int along, int a, int b)
{
    return axis == 0 ? int3(along, a, b) : (axis == 1 ? int3(a, along, b) : int3(a, b, along));
}

// children[i]: the child at (i & 1, (i >> 1) & 1, i >> 2)
int childIndex(int3 c)
{
    return c.x + 2 * c.y + 4 * c.z;
}

// The directional value of a 2x2x2 block for direction 0..5 (children as childIndex).
float4 directional(float4 children[8], int direction)
{
    int axis = direction / 2;
    int first = direction % 2 == 0 ? 0 : 1;
    float4 sum = float4(0.0f, 0.0f, 0.0f, 0.0f);
    for (int a = 0; a < 2; ++a)
    {
        for (int b = 0; b < 2; ++b)
        {
            sum += composite(children[childIndex(child(axis, first, a, b))],
                             children[childIndex(child(axis, 1 - first, a, b))]);
        }
    }
    return sum * 0.25f;
}
