// Lists of the non-empty 2x2x2 blocks of a level (the sparse work of injection and the
// optimised anisotropic mips; render/vct/blocks.py): `stamp` holds, per block, the
// generation (one per injection) that last found it non-empty, and each block stamped
// in this generation is appended once to the level's list, counts[level] entries long.

uint packBlock(uint3 at)
{
    return at.x | (at.y << 10) | (at.z << 20);
}

uint3 unpackBlock(uint packed)
{
    return uint3(packed & 1023u, (packed >> 10) & 1023u, packed >> 20);
}

// A list's entry for this thread: lists are dispatched as rows of 65536 threads (GL
// allows 65535 work groups along an axis, and a 256^3 volume lists 2M blocks, 16M
// injection threads), blocks.py `list_threads`.
uint listEntry(uint3 thread)
{
    return thread.x + (thread.y << 16);
}
