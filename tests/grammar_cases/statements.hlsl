// Statements: if/else chains, loops, switch fallthrough, jumps, discard, empty, blocks.
float4 main(float4 p : SV_Position) : SV_Target
{
    float a = p.x, b = 0, c[2];
    int i, j = 0;
    if (a > 1) b = 1;
    else if (a > 0.5) { b = 2; }
    else if (a > 0.25) b = 3; else { b = 4; }
    if (b) if (a) b++; else b--;          // dangling else binds to the inner if
    for (i = 0; i < 4; ++i) { if (i == 1) continue; if (i == 3) break; b += i; }
    for (;;) { break; }
    for (int k = 0, m = 1; k < m; k++) ;
    while (j < 3) j++;
    do { j--; } while (j > 0); do j++; while (j < 2);
    switch (j)
    {
    case 0:
    case 1: b += 1;                       // falls through
    case 2: { b += 2; break; } default: b = 0; break;
    }
    ;;
    { { c[0] = b; } c[1] = c[0]; }
    if (c[1] < 0) discard;
    return a > 2 ? p : float4(b, c[0], c[1], 1);
}
