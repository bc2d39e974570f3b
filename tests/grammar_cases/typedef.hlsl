// typedef of scalars, vectors, matrices, structs and arrays; typedefs of typedefs.
typedef float real;
typedef float3 real3;
typedef vector<float, 4> real4;
typedef matrix<float, 3, 3> real3x3;
typedef row_major float4x4 RowMat;
typedef const uint ConstIndex;
typedef float Weights[4];
typedef real3 Position, Direction;

struct Ray { Position origin; Direction dir; };
typedef Ray RayAlias;

real3 along(RayAlias r, real t)
{
    Weights w = { 1, 2, 3, 4 };
    return r.origin + r.dir * t * w[0];
}
