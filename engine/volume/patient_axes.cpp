#include "engine/volume/patient_axes.hpp"

#include <cmath>

namespace vistf {

std::optional<PatientAxes> normalized_axes(PatientAxes c) {
    for (auto& v : c) {
        const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if (!std::isfinite(n) || n < 1e-12) return std::nullopt;
        for (double& x : v) x /= n;
    }
    const double det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) - c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                       c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
    if (std::fabs(det) < 0.1) return std::nullopt;
    return c;
}

PatientAxes lps_to_ras(PatientAxes c) {
    for (auto& v : c) {
        v[0] = -v[0];
        v[1] = -v[1];
    }
    return c;
}

}  // namespace vistf
