#pragma once
// When a loop over particles, pairs or chunks is worth a parallel region.
//
// Opening an OpenMP region costs a few microseconds on an idle machine and
// milliseconds when the cores are oversubscribed (ctest -j, other jobs): for
// a few particles it costs more than the work. Every loop below this size runs
// on the calling thread. The loops are element-wise or reduce in a fixed
// chunk order, so the result does not depend on which branch runs.

#include <cstddef>

namespace cemdem {

inline constexpr std::size_t parallel_min_items = 2048; // particles or pairs
inline constexpr std::size_t parallel_min_chunks = 4;   // chunks of a chunked loop

} // namespace cemdem
