#pragma once
// The rising-bubble benchmark of Hysing et al. 2009 (Int. J. Numer. Meth.
// Fluids 60, 1259): the figures of one group, MooNMD (group 3, the finest level
// l4), recomputed from its raw time series (status VERIFIED_RAW in the data's
// header; case 2's y_c(t = 3) interpolated from the same series, 1.1377, TP2D
// 1.1380). Case 2 has two maxima of the rise velocity; this is the first, the
// global one.

namespace sph::references {

struct HysingFigures {
  double rise_velocity_max, t_rise_velocity_max, circularity_min, t_circularity_min, y_centroid_t3;
};

// Test cases 1 and 2.
inline constexpr HysingFigures hysing2009_moonmd[2] = {{0.2417, 0.9239, 0.9013, 1.9000, 1.0818},
                                                       {0.2502, 0.7317, 0.5144, 3.0000, 1.1377}};

}  // namespace sph::references
