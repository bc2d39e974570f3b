// Resources the light pre-pass material pass offers (registers reserved for passes:
// b4-b7, t64-t127, s12-s15, u4-u7).
// Light pre-pass light accumulation (rgb: diffuse light, a: specular intensity).
Texture2D lightBuffer : register(t64);
