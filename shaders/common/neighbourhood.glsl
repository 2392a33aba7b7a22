// Neighbourhood operations shared by the voxel features (voxel_features.comp) and the rule
// attributes (rule_attributes.comp): the central-difference gradient and the moments of the
// values in a window. C++ twin: compute/preprocess/neighbourhood.hpp, operation for operation,
// so both round alike (`precise` keeps the compiler from fusing multiply-adds).
// Include after defining `float at(int x, int y, int z)`, the value at a voxel of the volume,
// and optionally WINDOW_SAMPLE(s), a statement run on each value `s` the window visits (the
// voxel features' histogram), so that its loop need not be walked twice.
#ifndef VISTF_NEIGHBOURHOOD_GLSL
#define VISTF_NEIGHBOURHOOD_GLSL
#ifndef WINDOW_SAMPLE
#define WINDOW_SAMPLE(s)
#endif

// Central differences at p over the physical spacing, one-sided at the border.
struct CentralDifferences {
    ivec3 lo, hi;   // the neighbours p - 1 and p + 1, clamped to the volume
    vec3 dist;      // mm between them (0 along an axis of one voxel)
    vec3 g;         // the gradient (0 along an axis of one voxel)
    float g2;       // |g|^2
};

CentralDifferences central_differences(ivec3 p, ivec3 n, vec3 spacing) {
    const ivec3 lo = max(p - 1, ivec3(0)), hi = min(p + 1, n - 1);
    precise const float dx = float(hi.x - lo.x) * spacing.x, dy = float(hi.y - lo.y) * spacing.y, dz = float(hi.z - lo.z) * spacing.z;
    precise const float gx = dx > 0.0 ? (at(hi.x, p.y, p.z) - at(lo.x, p.y, p.z)) / dx : 0.0;
    precise const float gy = dy > 0.0 ? (at(p.x, hi.y, p.z) - at(p.x, lo.y, p.z)) / dy : 0.0;
    precise const float gz = dz > 0.0 ? (at(p.x, p.y, hi.z) - at(p.x, p.y, lo.z)) / dz : 0.0;
    precise const float g2 = gx * gx + gy * gy + gz * gz;
    return CentralDifferences(lo, hi, vec3(dx, dy, dz), vec3(gx, gy, gz), g2);
}

// First-order statistics of the values in the box p - radius .. p + radius (the part inside
// the volume), population-normalised. `fourth`: also the third and fourth central moments.
struct WindowStatistics {
    float count;    // voxels in the window
    float mean, var, sd;
    float m3, m4;   // 0 unless `fourth`
};

WindowStatistics window_statistics(ivec3 p, ivec3 radius, ivec3 n, float c, bool fourth) {
    const ivec3 lo = max(p - radius, ivec3(0)), hi = min(p + radius, n - 1);
    // Moments of d = v - c about the centre value c: small numbers, so float keeps them.
    precise float s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0;
    for (int k = lo.z; k <= hi.z; ++k)
        for (int j = lo.y; j <= hi.y; ++j)
            for (int l = lo.x; l <= hi.x; ++l) {
                const float s = at(l, j, k);
                precise const float d = s - c;
                precise const float d2 = d * d;
                s1 += d;
                s2 += d2;
                if (fourth) {
                    s3 += d2 * d;
                    s4 += d2 * d2;
                }
                WINDOW_SAMPLE(s);
            }
    WindowStatistics w;
    w.count = float((hi.x - lo.x + 1) * (hi.y - lo.y + 1) * (hi.z - lo.z + 1));
    precise const float mu = s1 / w.count, e2 = s2 / w.count, e3 = s3 / w.count, e4 = s4 / w.count;
    precise const float mean = c + mu;
    precise const float var = max(e2 - mu * mu, 0.0);
    w.mean = mean;
    w.var = var;
    w.sd = sqrt(var);
    w.m3 = 0.0;
    w.m4 = 0.0;
    if (fourth) {
        precise const float m3 = e3 - 3.0 * mu * e2 + 2.0 * mu * mu * mu;
        precise const float m4 = e4 - 4.0 * mu * e3 + 6.0 * mu * mu * e2 - 3.0 * mu * mu * mu * mu;
        w.m3 = m3;
        w.m4 = m4;
    }
    return w;
}
#endif
