// Writes the 512 x 512 x 40 DICOM part (../shared/data/dicom/vs-seg-001-part) extended to
// Z slices for each Z given, as NIfTI, for bench/run_scaling_bench.sh to time `vistf auto-tf`
// on: the clinical 512 x 512 x 120 series the issue measured is the full version of this part,
// and 512^3 is the largest size it asks about. Slices beyond the part are mirrored back and
// forth through it (z, then reversed, ...), so the anatomy stays continuous, with no seams.
//   series_scaling_bench DICOM_FOLDER OUT_FOLDER Z...
#include <cstdio>
#include <filesystem>
#include <string>

#include "engine/io/nifti_writer.hpp"
#include "engine/io/volume_reader.hpp"

using namespace vistf;

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: series_scaling_bench DICOM_FOLDER OUT_FOLDER Z...\n");
        return 2;
    }
    const Volume part = io::read_volume(argv[1]);
    const std::size_t slice = part.dims[0] * part.dims[1] * scalar_size(part.type), nz = part.dims[2];
    for (int i = 3; i < argc; ++i) {
        const std::size_t z = std::stoul(argv[i]);
        Volume v = part;
        v.dims[2] = z;
        v.data.resize(z * slice);
        for (std::size_t k = 0; k < z; ++k) {
            const std::size_t period = k % (2 * nz), from = period < nz ? period : 2 * nz - 1 - period;  // mirrored
            std::copy_n(part.data.begin() + static_cast<std::ptrdiff_t>(from * slice), slice, v.data.begin() + static_cast<std::ptrdiff_t>(k * slice));
        }
        const auto path = std::filesystem::path(argv[2]) / ("series_" + std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" + std::to_string(z) + ".nii");
        io::write_nifti(path, v);
        std::printf("%s\n", path.c_str());
    }
    return 0;
}
