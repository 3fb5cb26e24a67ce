find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_executable(unit_tests
  unit/main.cpp
  unit/test_kernel.cpp
  unit/test_cell_grid.cpp
  unit/test_formulations.cpp
  unit/test_solver.cpp
  unit/test_periodic.cpp
  unit/test_operators.cpp
  unit/test_phase_contour.cpp
  unit/test_surface_tension.cpp
  unit/test_registry.cpp
  unit/test_reinitialisation.cpp
  unit/test_energy.cpp
  unit/test_interface_acceleration.cpp
  unit/test_formulation_terms.cpp
)


target_link_libraries(unit_tests PRIVATE sph_core sph_measures sph_scenes sph_run sph_verification Catch2::Catch2 sph_warnings)
catch_discover_tests(unit_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# One ctest entry per pytest file, so that `ctest -j` runs them side by side.
file(GLOB pytest_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(file ${pytest_files})
  get_filename_component(stem ${file} NAME_WE)
  add_test(NAME pytest:${stem}
    COMMAND ${SPH_PYTHON} -m pytest -q -p no:cacheprovider ${file}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pytest:${stem} PROPERTIES ENVIRONMENT "SPH_EXE=$<TARGET_FILE:sph>")
endforeach()
