#pragma once
// The tree of a DICOMDIR's directory records (PS3.3 F.3): PATIENT > STUDY > SERIES > records
// that name files, linked by byte offsets (PS3.10 §8.6) or, where the offsets cannot be used,
// nested by the records' order and types. Both take time linear in the records, whatever the
// offsets say, and give each record one parent at most, so that a walk of the tree ends.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vistf::io::dicomdir {

/// 0 PATIENT, 1 STUDY, 2 SERIES, 3 any other type (IMAGE, RT DOSE, ...: a record naming a file).
int record_level(std::string_view type);

/// What linking needs of a directory record.
struct RecordLink {
    int level = 3;                      ///< record_level() of its Directory Record Type (0004,1430)
    std::uint32_t next = 0, lower = 0;  ///< (0004,1400), (0004,1420): offsets of other records' items; 0 for none
    std::uint64_t offset = 0;           ///< of its own item, from the file's first byte
};

/// The top-level records and each record's children: indices into the records, in order.
struct Tree {
    std::vector<std::size_t> roots;
    std::vector<std::vector<std::size_t>> children;
};

/// Nested by order and types: a record belongs to the nearest record before it of a higher level.
Tree tree_in_order(const std::vector<RecordLink>& records);

/// Linked by offsets; nullopt when an offset lands on no record's item. `first_root` is the
/// Offset of the First Directory Record of the Root Directory Entity (0004,1200); 0 reads
/// the chain from the first record. A record's children are the chain of next records from
/// its lower one; the roots are the chain from `first_root`. Each record is claimed by the
/// first record (or the roots' chain) to reach it, and a chain stops at a record already
/// claimed. A record no chain reaches becomes a root, and records whose lower offsets loop
/// (so that no root reaches them) are left out: each with a warning naming `name`.
std::optional<Tree> tree_by_offsets(const std::vector<RecordLink>& records, std::uint32_t first_root, std::vector<std::string>& warnings,
                                    const std::string& name);

}  // namespace vistf::io::dicomdir
