// PCG hash (O'Neill), the same integer arithmetic as engine/render/reference_renderer.cpp,
// so jittered ray starts agree bit for bit between GPU and CPU.
#ifndef VISTF_HASH_GLSL
#define VISTF_HASH_GLSL
uint pcg_hash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
// Uniform in [0, 1) from a pixel index and a seed.
float hash01(uint i, uint seed) { return float(pcg_hash(i ^ pcg_hash(seed)) >> 8) * (1.0 / 16777216.0); }
#endif
