#pragma once
// DICOMDIR: the index of a patient CD or DVD (DICOM PS3.10 Media Storage Directory). Its
// directory records form a tree, PATIENT > STUDY > SERIES > IMAGE (or another record naming
// a file), linked by byte offsets; each file record's Referenced File ID names a file by path
// components relative to the DICOMDIR's folder. The index and the files' headers are read by
// vistf's own bounded element walk (dicom_elements.hpp), so a malformed index is an error or
// a warning, not a decoder abort; a series it lists is decoded by GDCM (read_dicom_files).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/bytes.hpp"
#include "engine/util/progress.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::io {

struct DicomdirPatient {
    std::string name, id;  ///< Patient's Name (as stored, ^-separated), Patient ID; empty when absent
};

struct DicomdirStudy {
    std::size_t patient = 0;  ///< index into DicomdirListing::patients
    std::string uid, id, date, description;  ///< Study Instance UID, Study ID, Study Date (YYYYMMDD)
};

struct DicomdirSeries {
    std::size_t study = 0;  ///< index into DicomdirListing::studies
    std::string uid, modality, number, description;  ///< Series Instance UID, Modality, Series Number
    /// The files its records name, resolved under the DICOMDIR's folder (a name's case may
    /// differ from the record's, as on ISO 9660 discs); a file not found keeps the path the
    /// record gives and counts in `missing`.
    std::vector<std::string> files;
    std::size_t missing = 0;
    /// Columns, rows and frames summed over its files, from their headers (or the records'
    /// Rows and Columns when a file is missing); 0 when no file says.
    std::array<std::int64_t, 3> dims{0, 0, 0};
    bool mixed_sizes = false;  ///< its files' rows and columns differ: not one volume
};

/// What a DICOMDIR lists, in its records' order. Series are chosen by their 1-based place in
/// `series` (`--series N`) or their UID. A study or series outside a PATIENT (or STUDY)
/// record belongs to an unnamed placeholder patient (study), with a warning.
struct DicomdirListing {
    std::string source;  ///< the DICOMDIR file
    std::vector<DicomdirPatient> patients;
    std::vector<DicomdirStudy> studies;
    std::vector<DicomdirSeries> series;
    std::vector<std::string> warnings;  ///< records it skipped or read in file order
};

/// True when the bytes are a DICOM file whose Media Storage SOP Class (0002,0002) is Media
/// Storage Directory Storage (1.2.840.10008.1.3.10). Reads the file meta group only.
bool is_dicomdir(ByteView file);
/// The DICOMDIR file `path` is (by its bytes) or, for a folder, the DICOMDIR file it holds
/// (named DICOMDIR in any case); nullopt otherwise.
std::optional<std::filesystem::path> dicomdir_at(const std::filesystem::path& path);

/// Reads the index and the headers of the files it names. Throws InputError naming the file
/// when it is no DICOMDIR, or its records cannot be read.
DicomdirListing list_dicomdir(const std::filesystem::path& dicomdir, const Progress& progress = Progress::none());

/// The index into listing.series that `selector` picks: "N" (1-based) or a Series Instance
/// UID; "" picks the only series. Throws InputError naming --series and listing the choices
/// when it picks none (or "" and there are several).
std::size_t select_series(const DicomdirListing& listing, std::string_view selector);

/// One series of a DICOMDIR, chosen by `selector` as select_series does, read as a DICOM
/// series (read_dicom_files); its source names the DICOMDIR and the series.
Volume read_dicomdir_series(const std::filesystem::path& dicomdir, std::string_view selector, const Progress& progress = Progress::none(),
                            std::int64_t frame = 0, const std::function<void(std::string_view)>& decoder_log = {});

/// "CT, 4 images, 512 x 512 x 4": what a series holds, as the listing and messages print it.
std::string describe_series(const DicomdirSeries& s);

}  // namespace vistf::io
