find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_executable(unit_tests
  unit/main.cpp
  unit/test_kernel.cpp
  unit/test_cell_grid.cpp
  unit/test_neighbour_list.cpp
  unit/test_formulations.cpp
  unit/test_solver.cpp
  unit/test_periodic.cpp
  unit/test_operators.cpp
  unit/test_phase_contour.cpp
  unit/test_surface_tension.cpp
  unit/test_viscous_stress.cpp
  unit/test_registry.cpp
  unit/test_reinitialisation.cpp
  unit/test_energy.cpp
  unit/test_interface_acceleration.cpp
  unit/test_formulation_terms.cpp
  unit/test_checkpoint.cpp
  unit/test_record_buffer.cpp
  unit/test_integrators.cpp
)


# Compile time, not the product's speed: Catch2's main needs no optimisation (release 39 ->
# 19 s), and the test-only formulation's pair loops run tiny cases (66 -> 23 s at -O1).
set_source_files_properties(unit/main.cpp PROPERTIES COMPILE_OPTIONS -O0)
set_source_files_properties(unit/test_registry.cpp PROPERTIES COMPILE_OPTIONS -O1)

target_link_libraries(unit_tests PRIVATE sph_core sph_measures sph_scenes sph_run sph_verification Catch2::Catch2 sph_warnings)
# `ctest -j N` runs N entries at once, so each runs on one thread unless it asks for more:
# two OpenMP processes of two threads each on two cores wait at every barrier for a thread
# the other holds (the hydrostatic unit test: 9 s alone, 203 s beside its twin; one thread
# each: 9 s side by side). The thread tests set their own counts, and their threads sleep
# at a barrier instead of spinning (test_reference.py, two threads beside a busy core: 120 s
# spinning, 78 s passive).
set(SPH_TEST_ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
catch_discover_tests(unit_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  PROPERTIES ENVIRONMENT "${SPH_TEST_ENVIRONMENT}")

if(SPH_SANITIZE)
  # The sanitizer build runs short scenes, faults, a checkpoint cycle and the
  # input fuzzing with its own binary (the whole suite is the release build's).
  add_test(NAME sanitized_runs
    COMMAND ${SPH_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sanitized.py
            ${CMAKE_CURRENT_SOURCE_DIR}/python/test_fuzz_input.py
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sanitized_runs PROPERTIES ENVIRONMENT "SPH_EXE=$<TARGET_FILE:sph>;SPH_FUZZ_EXAMPLES=20")
else()
  # One ctest entry per pytest file, so that `ctest -j` runs them side by side
  # (test_sanitized.py is the sanitizer build's).
  file(GLOB pytest_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  list(REMOVE_ITEM pytest_files ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sanitized.py)
  foreach(file ${pytest_files})
    get_filename_component(stem ${file} NAME_WE)
    add_test(NAME pytest:${stem}
      COMMAND ${SPH_PYTHON} -m pytest -q -p no:cacheprovider ${file}
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(pytest:${stem} PROPERTIES ENVIRONMENT "SPH_EXE=$<TARGET_FILE:sph>;${SPH_TEST_ENVIRONMENT}")
  endforeach()
endif()
