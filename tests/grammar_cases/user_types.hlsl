// A struct name and a typedef name used as types everywhere a type can appear:
// parameters, return types, locals, arrays, casts, constructors, members, templates.
struct Material { float3 albedo; float rough; };
typedef float3 Color;
typedef Material Mat;

StructuredBuffer<Material> materials;
static const Color kWhite = Color(1, 1, 1);

struct Layer { Mat base; Color tint[2]; };
Material blend(Material a, in Mat b, float t)
{
    Material r = (Material)0;
    Color c = lerp(a.albedo, (Color)b.albedo, t);
    r.albedo = c;
    r.rough = lerp(a.rough, b.rough, t);
    return r;
}

Color shade(Layer layers[2], uint i)
{
    Mat m = blend(layers[0].base, materials[i], 0.5f);
    Material arr[2] = { m, (Mat)0 };
    return arr[1].albedo + Color(m.albedo) * layers[1].tint[0] + kWhite;
}
