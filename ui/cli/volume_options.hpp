#pragma once
// Options shared by every subcommand that reads a volume: the raw layout
// (--dims XxYxZ --type T [--spacing a,b,c] [--endian little|big] [--header-bytes N]).
#include <string>

#include "engine/io/volume_reader.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"

namespace vistf::cli {

/// Also wires the reader to the command line's progress printer.
io::ReadOptions parse_volume_options(ArgParser& args, const GlobalOptions& global);
extern const char* const kVolumeOptionsHelp;

}  // namespace vistf::cli
