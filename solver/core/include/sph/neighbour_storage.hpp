#pragma once

namespace sph {

// How the neighbour list stores its entries (sph/neighbour_list.hpp); results are
// bitwise the same either way.
enum class NeighbourStorage { indices, compact };

}  // namespace sph
