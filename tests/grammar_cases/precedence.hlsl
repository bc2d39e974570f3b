// Expressions whose value depends on C precedence and associativity. The expected value of
// each, for a = 10, b = 3, c = 2, d = 5, e = 7, t = true, f = false, is in its comment.
int4 precedence(int a, int b, int c, int d, int e, bool t, bool f)
{
    int r0 = a - b - c;            // (10-3)-2 = 5
    int r1 = a / b / c;            // (10/3)/2 = 1
    int r2 = a - b * c;            // 10-(3*2) = 4
    int r3 = a << 1 + 2;           // 10<<3 = 80
    int r4 = a | b ^ c & d;        // 10|(3^(2&5)) = 10|(3^0) = 11
    int r5 = -a * b;               // (-10)*3 = -30
    bool r6 = !a == b;             // (!10)==3 -> false
    int r7 = t ? b : f ? c : d;    // t ? b : (f ? c : d) = 3
    int x, y, z;
    x = y = z = c;                 // right-assoc: all 2
    int r8 = a > b == c > d;       // (10>3)==(2>5) -> 0
    int r9 = a & b == b;           // a & (b==b) = 10 & 1 = 0
    int r10 = ~a + 1;              // (~10)+1 = -10
    bool r11 = t || f && f;        // t || (f && f) = true
    int r12 = a % b * c;           // (10%3)*2 = 2
    int r13 = a++ + ++b;           // 10 + 4 = 14
    int r14 = e - -c;              // 7 - (-2) = 9
    x += y *= 2;                   // y = 4, x = 6
    return int4(r0 + r1 + r2 + r3 + r4 + r5 + r6 + r7, r8 + r9 + r10 + r11, r12 + r13 + r14, x);
}
