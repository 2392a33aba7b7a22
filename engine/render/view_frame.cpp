#include "engine/render/view_frame.hpp"

#include <cmath>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf {

std::array<double, 3> ViewFrame::to_grid(const std::array<double, 3>& d) const {
    std::array<double, 3> g{0, 0, 0};
    for (int k = 0; k < 3; ++k) g[static_cast<std::size_t>(axis[k])] += sign[k] * d[static_cast<std::size_t>(k)];
    return g;
}

int ViewFrame::permutation_sign() const {
    int inversions = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) inversions += axis[i] > axis[j];
    return inversions % 2 ? -1 : 1;
}

ViewFrameOptions parse_view_frame_options(const std::optional<std::string>& up, const std::vector<std::string>& flips) {
    ViewFrameOptions o;
    if (up) {
        const std::string& u = *up;
        if (u.size() != 2 || (u[0] != '+' && u[0] != '-') || u[1] < 'x' || u[1] > 'z')
            throw UsageError("--up must be one of +x -x +y -y +z -z (the grid axis that points up), got \"" + u + "\"");
        o.up = u;
    }
    for (const auto& f : flips)
        for (const auto part : text::split(f, ", ")) {
            if (part.size() != 1 || part[0] < 'x' || part[0] > 'z') throw UsageError("--flip takes x, y or z (a grid axis to mirror), got \"" + f + "\"");
            o.flip.push_back(part[0]);
        }
    return o;
}

ViewFrame view_frame(const std::optional<PatientAxes>& axes, const ViewFrameOptions& options) {
    ViewFrame f;
    if (options.up) {
        // Up is grid axis a (sign s); the other two follow cyclically, with signs that keep
        // the frame a rotation.
        const int a = (*options.up)[1] - 'x';
        const int s = (*options.up)[0] == '+' ? 1 : -1;
        f.axis = {(a + 1) % 3, (a + 2) % 3, a};
        f.sign = {1, s, s};
        f.convention = "grid axes, " + *options.up + " up (--up)";
    } else if (axes) {
        std::array<bool, 3> taken{false, false, false};
        ViewFrame p;
        bool ok = true;
        for (int j = 0; j < 3; ++j) {
            const auto& c = (*axes)[static_cast<std::size_t>(j)];
            int k = 0;
            for (int m = 1; m < 3; ++m)
                if (std::fabs(c[static_cast<std::size_t>(m)]) > std::fabs(c[static_cast<std::size_t>(k)])) k = m;
            if (taken[static_cast<std::size_t>(k)]) ok = false;
            taken[static_cast<std::size_t>(k)] = true;
            p.axis[static_cast<std::size_t>(k)] = j;
            p.sign[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)] < 0 ? -1 : 1;
        }
        if (ok) {
            f = p;
            f.convention = "patient axes from the file: +x right, +y anterior, +z superior";
        }
    }
    for (const char c : options.flip) {
        const int a = c - 'x';
        for (int k = 0; k < 3; ++k)
            if (f.axis[static_cast<std::size_t>(k)] == a) f.sign[static_cast<std::size_t>(k)] = -f.sign[static_cast<std::size_t>(k)];
        f.convention += std::string(", ") + c + " flipped (--flip)";
    }
    return f;
}

}  // namespace vistf
