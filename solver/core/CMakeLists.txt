# sph_core: numerics only (particles, kernels, grid, neighbour list, EOS,
# boundaries, pair loop, integrators, the time loop). No scene, no GSL.
add_library(sph_core
  src/rates.cpp
  src/rates_wendland.cpp
  src/rates_cubic.cpp
  src/rates_quintic.cpp
  src/solver.cpp
  src/surface_tension.cpp
  src/dummy_walls.cpp
  src/wall_geometry.cpp
)
target_include_directories(sph_core PUBLIC include)
target_link_libraries(sph_core
  PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen fmt::fmt
  PRIVATE sph_warnings)
