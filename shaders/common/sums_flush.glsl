// ...then into the 64-bit sums of a bin with carry: two 32-bit atomics, so the sums are exact
// and independent of the order in which invocations add. Include after declaring the buffer
// `sums` (uvec2 per bin: lo, hi).
void flush_sums(uint bin, uvec2 s) {
    if (s.x == 0u && s.y == 0u) return;
    const uint old = atomicAdd(sums[bin].x, s.x);
    const uint high = s.y + (old > 0xffffffffu - s.x ? 1u : 0u);
    if (high != 0u) atomicAdd(sums[bin].y, high);
}
