# sph_measures: what scenes measure on particles (colour field, iso-contour,
# interface measures, the damped-cosine fit with GSL).
add_library(sph_measures
  src/colour_field.cpp
  src/damped_cosine_fit.cpp
  src/interface_measures.cpp
  src/iso_contour.cpp
  src/phase_contour.cpp
)
target_include_directories(sph_measures PUBLIC include)
target_link_libraries(sph_measures PUBLIC sph_core PRIVATE GSL::gsl sph_warnings)
