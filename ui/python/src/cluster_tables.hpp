#pragma once
// A clustering session's tables as Python lists of dicts, shared by vistf.cluster's result
// and vistf.ClusterSession (bind_structures.cpp defines them).
#include <array>
#include <cstdint>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "compute/cluster/overview.hpp"
#include "compute/cluster/session.hpp"

namespace vistf::python {

/// The cluster-id volume as (z, y, x) uint16.
pybind11::array ids_array(const std::vector<std::uint16_t>& ids, const std::array<std::size_t, 3>& dims);
/// Per cluster: id (1..k), size, mean_intensity, mean_gradient, weight (the CLI report's "clusters").
pybind11::list cluster_table(const ClusterSession& s);
/// Per saved structure: name, clusters (ids 1..k), rgb, opacity.
pybind11::list structure_table(const ClusterSession& s);
/// Per cluster: rgb, opacity.
pybind11::list style_table(const std::vector<ClusterStyle>& styles);

}  // namespace vistf::python
