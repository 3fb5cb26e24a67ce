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
  unit/test_checkpoint.cpp
)


target_link_libraries(unit_tests PRIVATE sph_core sph_measures sph_scenes sph_run sph_verification Catch2::Catch2 sph_warnings)
catch_discover_tests(unit_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

if(SPH_SANITIZE)
  # The sanitizer build runs short scenes, faults and a checkpoint cycle of its
  # own binary (the whole suite is the release build's).
  add_test(NAME sanitized_runs
    COMMAND ${SPH_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_sanitized.py
            ${CMAKE_CURRENT_SOURCE_DIR}/python/test_fuzz_input.py
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sanitized_runs PROPERTIES ENVIRONMENT "SPH_EXE=$<TARGET_FILE:sph>;SPH_FUZZ_EXAMPLES=20")
else()
  # Three pytest processes, so that ctest -j runs the faults, checkpoint and
  # fuzz tests beside the rest of the suite.
  set(separate test_faults.py test_checkpoint.py test_fuzz_input.py)
  set(ignored)
  foreach(f ${separate} test_sanitized.py)
    list(APPEND ignored --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/${f})
  endforeach()
  add_test(NAME pytest
    COMMAND ${SPH_PYTHON} -m pytest -q ${ignored} ${CMAKE_CURRENT_SOURCE_DIR}/python
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME pytest_faults_checkpoints
    COMMAND ${SPH_PYTHON} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python/test_faults.py
            ${CMAKE_CURRENT_SOURCE_DIR}/python/test_checkpoint.py
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME pytest_fuzz_input
    COMMAND ${SPH_PYTHON} -m pytest -q ${CMAKE_CURRENT_SOURCE_DIR}/python/test_fuzz_input.py
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pytest pytest_faults_checkpoints pytest_fuzz_input
                       PROPERTIES ENVIRONMENT "SPH_EXE=$<TARGET_FILE:sph>")
endif()
