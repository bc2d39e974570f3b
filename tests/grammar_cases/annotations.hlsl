// FX annotation blocks on globals, textures and cbuffer members, and the surface dialect's
// ui_<widget>_<args...>_<Label> semantic form.
float gloss <string UIName = "Gloss"; float UIMin = 0; float UIMax = 1; float UIStep = 0.01;> = 0.5;
float3 tintColor <string UIWidget = "Color"; string UIName = "Tint";> = { 1, 1, 1 };
Texture2D diffuseMap <string ResourceName = "diffuse.dds"; string UIName = "Diffuse";>;
int mode < string UIName = "Mode"; int UIMin = 0; int UIMax = 3; > = 1;
bool enable <bool UIVisible = true;> = true;

cbuffer Material
{
    float glossiness  : ui_slider_0_255_Glossiness;
    float cutoff      : ui_slider_0_1_Cutoff;
    float3 tint       : ui_color_Tint;
    float enableFog   : ui_checkbox_EnableFog;
    float roughness <string UIName = "Roughness"; float UIMin = 0.0; float UIMax = 1.0;> = 0.8;
    float4 params[2] <string UIName = "Params";>;
};
