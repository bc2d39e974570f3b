// Numeric and boolean literal forms, and strings (only legal inside annotations/attributes).
static const float f0 = 1.0f, f1 = 2.0h, f2 = .5, f3 = 5., f4 = 1e-3, f5 = 1.5e+10f;
static const float f6 = 2.5E3, f7 = 0.5H, f8 = 3.25F, f9 = 1.0L, f10 = 7e2f, f11 = 0.0;
static const uint u0 = 3u, u1 = 0x1F, u2 = 0xFFu, u3 = 42U, u4 = 0XABCDEF;
static const int i0 = 017, i1 = 0, i2 = 1L, i3 = -12, i4 = 2147483647;
static const bool b0 = true, b1 = false;
static const half h0 = 2h, h1 = 4H;
float gloss <string UIName = "Gloss \"quoted\""; string Desc = "";> = 0.5;
float4 main() : SV_Target { return float4(f0 + f5, u1 + u4, i0 + i2, b0 ? f4 : f3); }
