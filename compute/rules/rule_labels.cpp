#include "compute/rules/rule_labels.hpp"

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf {

bool is_png_list(const std::string& labels) {
    for (const auto& part : text::split(labels, ","))
        if (!text::lower(std::string(part)).ends_with(".png")) return false;
    return true;
}

RuleLabels rule_labels(const Volume& volume, const LabelSource& source) {
    RuleLabels l;
    l.name = source.name;
    if (!source.pngs.empty()) {
        if (!source.slices) throw OptionError("PNG masks need {slices} naming the slice of each");
        if (source.target_label) throw OptionError("{target-label} applies to a label volume, not to PNG masks");
        l.slices = labels_from_pngs(volume.dims, source.axis, *source.slices, source.pngs);
        return l;
    }
    if (!source.mask) throw std::invalid_argument("rule_labels: neither masks nor a label volume");
    const Volume& mask = *source.mask;
    const std::string name = source.name.empty() ? "the label volume" : source.name;
    if (mask.dims != volume.dims)
        throw InputError(name + ": its grid " + std::to_string(mask.dims[0]) + "x" + std::to_string(mask.dims[1]) + "x" + std::to_string(mask.dims[2]) +
                         " differs from " + (volume.source.empty() ? std::string("the volume") : volume.source) + "'s");
    std::vector<std::uint8_t> truth = target_of(mask, source.target_label);
    const auto slices = source.slices ? *source.slices : slices_through_target(truth, volume.dims, source.axis, name);
    l.slices = labels_from_volume(mask, source.axis, slices, source.target_label, name);
    l.truth = std::move(truth);
    return l;
}

}  // namespace vistf
