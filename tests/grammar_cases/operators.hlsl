// Every operator: arithmetic, compound assignment, ++/--, comparison, logical, bitwise,
// shifts, unary, ternary (nested), comma, subscript, call and member access.
int4 ops(int a, int b, uint u, float f, bool t)
{
    int r = a + b - a * b / (b | 1) % 7;
    r += a; r -= b; r *= 2; r /= 3; r %= 5;
    r <<= 1; r >>= 2; r &= 0xFF; r |= 0x100; r ^= a;
    uint s = (u << 3) | (u >> 2) & ~u ^ 0x5u;
    int pre = ++a + --b, post = a++ - b--;
    bool l = (a < b) || (a <= b) && (a > b) || (a >= b) && (a == b) || (a != b) || !t;
    float g = -f + +f * f--, h = ++f;
    int tern = t ? a : b > 0 ? b : (l ? 1 : -1);
    int comma = (a = 1, b = 2, a + b);
    float4 v = 0;
    v.x = (v.y = 3);
    int k = (a ^ b) & (a | b) ^ ~r;
    return int4(r + pre + post + tern + comma + k, s, g + h, l);
}
