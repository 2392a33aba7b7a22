// 2^-24 fixed point: what every sample adds to the 64-bit visibility sums, identical in
// visibility.comp and visibility_replay.comp (and to_fixed in compute/visibility).
uint to_fixed(float value) {
    precise float scaled = value * 16777216.0 + 0.5;
    return uint(scaled);
}

// 64-bit (lo, hi) accumulation in registers...
void add64(inout uvec2 s, uint v) {
    s.x += v;
    if (s.x < v) s.y += 1u;
}
