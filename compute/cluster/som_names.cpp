// The SOM's modes and initial maps by the names both front ends take.
#include "compute/cluster/som.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

SomParams::Mode parse_som_mode(const std::string& name) {
    for (const SomParams::Mode m : {SomParams::Mode::batch, SomParams::Mode::online})
        if (name == som_mode_name(m)) return m;
    throw OptionError("{mode} must be batch or online, got \"" + literal_in_option_words(name) + "\"");
}

const char* som_mode_name(SomParams::Mode mode) { return mode == SomParams::Mode::batch ? "batch" : "online"; }

SomParams::Init parse_som_init(const std::string& name) {
    if (name == "pca") return SomParams::Init::pca;
    if (name == "random") return SomParams::Init::random;
    throw OptionError("{init} must be pca or random, got \"" + literal_in_option_words(name) + "\"");
}

}  // namespace vistf
