#include "engine/io/volume_wire.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

#include "engine/io/child_process.hpp"
#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"

namespace vistf::io {

namespace {

// "VISTFVOL" then the version: a result that does not start so is not one of ours.
constexpr char kMagic[8] = {'V', 'I', 'S', 'T', 'F', 'V', 'O', 'L'};
constexpr std::uint64_t kVersion = 1;

std::string_view cut(std::string_view s, std::size_t limit) { return s.substr(0, std::min(s.size(), limit)); }

void write_f64s(int fd, const double* p, std::size_t n) { write_all(fd, p, n * sizeof(double)); }

std::optional<ScalarType> scalar_type_of(std::uint64_t raw) {
    for (ScalarType t : {ScalarType::u8, ScalarType::i8, ScalarType::u16, ScalarType::i16, ScalarType::u32, ScalarType::i32, ScalarType::f32, ScalarType::f64})
        if (static_cast<std::uint64_t>(t) == raw) return t;
    return std::nullopt;
}

// Reads the wire, each failure an InputError "<name>: the decoder's result <what>".
class WireReader {
public:
    WireReader(int fd, const std::string& name) : fd_(fd), name_(name) {}

    [[noreturn]] void fail(const std::string& what) const { throw InputError(name_ + ": the decoder's result " + what); }

    void get(void* p, std::size_t n) const {
        if (!read_all(fd_, p, n)) fail("is cut short");
    }
    std::uint64_t u64() const {
        std::uint64_t v = 0;
        get(&v, sizeof v);
        return v;
    }
    std::int64_t i64() const { return static_cast<std::int64_t>(u64()); }
    // A 0/1 flag: anything else is a lie.
    bool flag(const char* what) const {
        const std::uint64_t v = u64();
        if (v > 1) fail("has " + std::string(what) + " flag " + std::to_string(v) + ", neither 0 nor 1");
        return v == 1;
    }
    // Doubles that must all be finite.
    void finite(double* p, std::size_t n, const char* what) const {
        get(p, n * sizeof(double));
        for (std::size_t k = 0; k < n; ++k)
            if (!std::isfinite(p[k])) fail("has a non-finite " + std::string(what) + " (" + std::to_string(p[k]) + ")");
    }
    std::string text(std::size_t limit, const char* what) const {
        const std::uint64_t n = u64();
        if (n > limit) fail("has a " + std::string(what) + " of " + std::to_string(n) + " bytes (at most " + std::to_string(limit) + ")");
        std::string s(static_cast<std::size_t>(n), '\0');
        get(s.data(), s.size());
        return s;
    }
    bool at_end() const {
        char c = 0;
        return !read_all(fd_, &c, 1);
    }

private:
    int fd_;
    const std::string& name_;
};

}  // namespace

void send_volume(int fd, const Volume& v) {
    write_all(fd, kMagic, sizeof kMagic);
    write_u64(fd, kVersion);
    for (std::size_t d : v.dims) write_u64(fd, d);
    write_f64s(fd, v.spacing.data(), 3);
    write_u64(fd, static_cast<std::uint64_t>(v.type));
    write_u64(fd, v.patient_axes ? 1 : 0);
    if (v.patient_axes)
        for (const auto& axis : *v.patient_axes) write_f64s(fd, axis.data(), 3);
    write_u64(fd, v.origin ? 1 : 0);
    if (v.origin) write_f64s(fd, v.origin->data(), 3);
    write_u64(fd, static_cast<std::uint64_t>(v.frame));
    write_u64(fd, static_cast<std::uint64_t>(v.frames));
    write_string(fd, cut(v.modality, kMaxWireNameBytes));
    write_string(fd, cut(v.format, kMaxWireNameBytes));
    // Within the receiver's bounds: the last warning that fits says how many were left out.
    const std::size_t n = std::min(v.warnings.size(), kMaxWireWarnings);
    write_u64(fd, n);
    for (std::size_t k = 0; k < n; ++k) {
        if (k + 1 == n && n < v.warnings.size())
            write_string(fd, v.source + ": " + std::to_string(v.warnings.size() - n + 1) + " more warnings left out");
        else
            write_string(fd, cut(v.warnings[k], kMaxWireWarningBytes));
    }
    write_u64(fd, v.data.size());
    write_all(fd, v.data.data(), v.data.size());
}

Volume receive_volume(int fd, const std::string& name, std::int64_t frame) {
    const WireReader in(fd, name);
    char magic[sizeof kMagic];
    in.get(magic, sizeof magic);
    if (!std::equal(magic, magic + sizeof magic, kMagic)) in.fail("does not start as a volume");
    if (const std::uint64_t version = in.u64(); version != kVersion) in.fail("has version " + std::to_string(version) + ", not " + std::to_string(kVersion));
    std::uint64_t dims[3];
    for (std::uint64_t& d : dims) d = in.u64();
    Volume v;
    in.get(v.spacing.data(), sizeof v.spacing);
    const std::uint64_t raw_type = in.u64();
    const auto type = scalar_type_of(raw_type);
    if (!type) in.fail("has an unknown scalar type " + std::to_string(raw_type));
    v.type = *type;
    // The dims through the readers' own check (each >= 1, the product within the volume
    // limit, computed without overflow): its message then reads "<name>: the decoder's result: ...".
    VolumeHeader h;
    h.type = v.type;
    for (std::size_t a = 0; a < 3; ++a) {
        if (dims[a] > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
            in.fail("has dimension " + std::to_string(dims[a]) + " along axis " + std::to_string(a));
        h.dims[a] = static_cast<std::int64_t>(dims[a]);
    }
    const std::size_t bytes = checked_payload_bytes(h, name + ": the decoder's result");
    for (std::size_t a = 0; a < 3; ++a) v.dims[a] = static_cast<std::size_t>(dims[a]);
    for (std::size_t a = 0; a < 3; ++a)
        if (!(std::isfinite(v.spacing[a]) && v.spacing[a] > 0))
            in.fail("has spacing " + std::to_string(v.spacing[a]) + " along axis " + std::to_string(a) + " (not finite and positive)");
    if (in.flag("a patient axes")) {
        v.patient_axes.emplace();
        for (auto& axis : *v.patient_axes) in.finite(axis.data(), 3, "patient axis");
    }
    if (in.flag("an origin")) {
        if (!v.patient_axes) in.fail("has an origin without patient axes");
        v.origin.emplace();
        in.finite(v.origin->data(), 3, "origin");
    }
    v.frame = in.i64();
    v.frames = in.i64();
    if (v.frames < 1 || v.frame < 0 || v.frame >= v.frames)
        in.fail("is frame " + std::to_string(v.frame) + " of " + std::to_string(v.frames) + " (a frame from 0 to frames - 1, frames >= 1)");
    if (v.frame != frame) in.fail("is frame " + std::to_string(v.frame) + ", not the frame " + std::to_string(frame) + " asked for");
    v.modality = in.text(kMaxWireNameBytes, "modality");
    v.format = in.text(kMaxWireNameBytes, "format name");
    const std::uint64_t warnings = in.u64();
    if (warnings > kMaxWireWarnings) in.fail("has " + std::to_string(warnings) + " warnings (at most " + std::to_string(kMaxWireWarnings) + ")");
    for (std::uint64_t k = 0; k < warnings; ++k) v.warnings.push_back(in.text(kMaxWireWarningBytes, "warning"));
    if (const std::uint64_t n = in.u64(); n != bytes)
        in.fail("holds " + std::to_string(n) + " bytes of voxels, not the " + std::to_string(bytes) + " its " + std::to_string(v.dims[0]) + " x " +
                std::to_string(v.dims[1]) + " x " + std::to_string(v.dims[2]) + " " + std::string(scalar_name(v.type)) + " voxels take");
    v.data.resize(bytes);
    in.get(v.data.data(), v.data.size());
    if (!in.at_end()) in.fail("goes on after its voxels");
    v.source = name;
    return v;
}

}  // namespace vistf::io
