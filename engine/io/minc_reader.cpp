// MINC 1 and 2 alike: dimensions to grid and orientation, image-min / image-max scaling.
// As nibabel's minc1.py: the world space is RAS+; a spatial dimension's axis is its
// direction cosines (default: its own world axis) times its step; zooms are |step|
// (default 1); integer voxels clipped to the valid range (valid_range, else the type's)
// map linearly onto [image-min, image-max], which vary over the image's first one or two
// dimensions (per slice, per frame) or are scalars. Floating-point voxels are kept as stored.
// The first voxel's centre is sum_k cosines_k * start_k over the spatial dimensions, nibabel's
// affine translation: MINC's world coordinates, always defined (start defaults to 0).
#include <algorithm>
#include <limits>
#include <bit>
#include <cmath>
#include <string>

#include "engine/io/minc.hpp"
#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"
#include "engine/volume/patient_axes.hpp"

namespace vistf::io {

namespace {

// a * b for sizes taken from the file, refused where the product would not fit.
std::size_t checked_product(std::size_t a, std::int64_t b, const std::string& name) {
    if (b < 0 || (b > 0 && a > std::numeric_limits<std::size_t>::max() / static_cast<std::size_t>(b)))
        throw InputError(name + ": the image's dimensions are too large");
    return a * static_cast<std::size_t>(b);
}

int spatial_axis(const std::string& dim) { return dim == "xspace" ? 0 : dim == "yspace" ? 1 : dim == "zspace" ? 2 : -1; }

double raw_value(const Bytes& data, std::size_t i, ScalarType t, bool swapped) {
    const std::byte* p = data.data() + i * scalar_size(t);
    auto get = [&]<class T>(T) { return static_cast<double>(swapped ? load_swapped<T>(p) : load_le<T>(p)); };
    switch (t) {
        case ScalarType::u8: return get(std::uint8_t{});
        case ScalarType::i8: return get(std::int8_t{});
        case ScalarType::u16: return get(std::uint16_t{});
        case ScalarType::i16: return get(std::int16_t{});
        case ScalarType::u32: return get(std::uint32_t{});
        case ScalarType::i32: return get(std::int32_t{});
        case ScalarType::f32: return get(float{});
        case ScalarType::f64: return get(double{});
    }
    return 0;
}

}  // namespace

std::int64_t minc_frames(const std::vector<MincDimension>& dims, const std::string& name) {
    std::int64_t frames = 1;
    int spatial = 0;
    for (const MincDimension& d : dims) {
        if (d.length < 1) throw InputError(name + ": dimension " + d.name + " has length " + std::to_string(d.length));
        if (spatial_axis(d.name) >= 0) {
            ++spatial;
            continue;
        }
        if (spatial > 0)
            throw InputError(name + ": dimension " + d.name + " varies faster than a spatial one, which is not supported (only leading ones, e.g. time, become frames)");
        if (frames > (std::int64_t{1} << 40) / d.length) throw InputError(name + ": absurdly many frames");
        frames *= d.length;
    }
    if (spatial != 3) throw InputError(name + ": " + std::to_string(spatial) + " spatial dimensions (xspace, yspace, zspace); vistf reads volumes of three");
    return frames;
}

Volume minc_volume(MincImage image, std::int64_t frame, const std::string& format, const std::string& name) {
    const std::int64_t frames = minc_frames(image.dims, name);
    VolumeHeader vh;
    vh.format = format;
    check_frame(frame, frames, name, vh.warnings);
    vh.type = image.type;
    vh.big_endian = image.big_endian;
    const std::size_t lead = image.dims.size() - 3;  // the non-spatial dimensions
    PatientAxes columns{};
    std::array<bool, 3> used{};
    std::array<double, 3> origin{};
    for (std::size_t k = 0; k < 3; ++k) {
        const MincDimension& d = image.dims[lead + k];
        const auto axis = static_cast<std::size_t>(2 - k);  // the fastest MINC dimension is grid axis 0
        const int world = spatial_axis(d.name);
        if (used[static_cast<std::size_t>(world)]) throw InputError(name + ": dimension " + d.name + " appears twice");
        used[static_cast<std::size_t>(world)] = true;
        if (d.irregular) throw InputError(name + ": dimension " + d.name + " has irregular spacing, which is not supported");
        vh.dims[axis] = d.length;
        const double step = d.step.value_or(1.0);
        vh.spacing[axis] = std::fabs(step);
        std::array<double, 3> cosines{};
        cosines[static_cast<std::size_t>(world)] = 1;
        if (d.direction_cosines) cosines = *d.direction_cosines;
        for (std::size_t r = 0; r < 3; ++r) columns[axis][r] = cosines[r] * step;
        for (std::size_t r = 0; r < 3; ++r) origin[r] += cosines[r] * d.start.value_or(0.0);
    }
    sanitize_spacing(vh, name);
    vh.patient_axes = normalized_axes(columns);
    if (std::isfinite(origin[0]) && std::isfinite(origin[1]) && std::isfinite(origin[2])) vh.origin = origin;
    if (!vh.patient_axes) vh.warnings.push_back(name + ": the direction cosines give no orientation (zero, not finite or not independent): the volume is shown unoriented");
    const std::size_t volume_bytes = checked_payload_bytes(vh, name);
    if (image.data.size() != volume_bytes)
        throw InputError(name + ": the image holds " + std::to_string(image.data.size()) + " bytes for a volume of " + std::to_string(volume_bytes));
    auto framed = [&](Volume v) {
        v.frame = frame;
        v.frames = frames;
        return v;
    };
    if (is_float(image.type)) return framed(make_volume(std::move(vh), std::move(image.data), name));
    if (!image.has_min_max) {
        vh.warnings.push_back(name + ": no image-min / image-max: voxel values are kept as stored");
        return framed(make_volume(std::move(vh), std::move(image.data), name));
    }

    // image-min and image-max: over the image's first `nscales` dimensions.
    if (image.min_dims != image.max_dims) throw InputError(name + ": image-min and image-max have different dimensions");
    const std::size_t nscales = image.min_dims.size();
    if (nscales > 2) throw InputError(name + ": image-min / image-max vary over more than two dimensions");
    std::size_t scale_count = 1, inner = 1;
    for (std::size_t k = 0; k < image.dims.size(); ++k) {
        if (k < nscales) {
            if (image.min_dims[k] != image.dims[k].name) throw InputError(name + ": image-min / image-max dimensions do not lead the image's");
            scale_count = checked_product(scale_count, image.dims[k].length, name);
        } else {
            inner = checked_product(inner, image.dims[k].length, name);
        }
    }
    if (image.image_min.size() != scale_count || image.image_max.size() != scale_count)
        throw InputError(name + ": image-min / image-max hold " + std::to_string(image.image_min.size()) + " and " + std::to_string(image.image_max.size()) +
                         " values, expected " + std::to_string(scale_count));
    std::array<double, 2> range{scalar_lowest(image.type), scalar_highest(image.type)};
    if (image.valid_range) {
        range = *image.valid_range;
        if (!(range[0] >= scalar_lowest(image.type) && range[1] <= scalar_highest(image.type)))
            throw InputError(name + ": valid_range lies outside the range of its " + std::string(scalar_name(image.type)) + " voxels");
    }
    if (!(range[0] < range[1])) throw InputError(name + ": empty valid_range");
    const std::size_t n = volume_bytes / scalar_size(image.type);
    const std::size_t first = static_cast<std::size_t>(frame) * n;  // this frame's first voxel in the whole image
    if (inner == 0 || (first + n - 1) / inner >= scale_count)
        throw InputError(name + ": image-min / image-max do not cover frame " + std::to_string(frame) + " of the image");
    VolumeHeader as_float = vh;  // within the size limits as floats, before they are made
    as_float.type = ScalarType::f32;
    Bytes scaled(checked_payload_bytes(as_float, name));
    const bool swapped = image.big_endian != (std::endian::native == std::endian::big);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t s = (first + i) / inner;
        const double lo = image.image_min[s], hi = image.image_max[s];
        const double slope = (hi - lo) / (range[1] - range[0]), inter = lo - range[0] * slope;
        const double raw = std::clamp(raw_value(image.data, i, image.type, swapped), range[0], range[1]);
        if (!std::isfinite(slope) || !store_scalar(raw * slope + inter, ScalarType::f32, scaled.data() + 4 * i))
            throw InputError(name + ": image-min / image-max (" + std::to_string(lo) + ", " + std::to_string(hi) + ") give no finite value");
    }
    vh.type = ScalarType::f32;
    vh.big_endian = std::endian::native == std::endian::big;
    return framed(make_volume(std::move(vh), std::move(scaled), name));
}

}  // namespace vistf::io
