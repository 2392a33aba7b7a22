#pragma once
// The online SOM's steps on the host, fast: som_online_reference's arithmetic to the bit, laid
// out for the CPU. Each worker takes a band of rows; on it, each step does the previous step's
// update where its neighbourhood reaches and then this step's distances, and the workers meet
// once per step to agree on the BMU. The weights are kept feature by feature (7 planes of
// m x m) so that both loops run across neurons in vector registers; every neuron's sums are
// still taken in feature order, so each value is the one the serial loop computes.
#include <cstdint>
#include <vector>

#include "compute/cluster/som.hpp"
#include "compute/cluster/som_online.hpp"

namespace vistf {

/// Runs `steps` on `som` with `workers` threads (1 or more); `bmus` (may be null) receives each
/// step's BMU, the nearest neuron with ties to the lowest index.
void som_online_host(Som& som, const std::vector<float>& samples, const OnlineSteps& steps, std::vector<std::uint32_t>* bmus, unsigned workers);

}  // namespace vistf
