cmake_minimum_required(VERSION 3.25)
project(sph2phase VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPH_NATIVE "Optimise for the building machine (-march=native)" ON)
option(SPH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SPH_BUILD_TESTS "Build the unit tests and register the pytest suite" ON)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(GSL REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Python that sees Debian's packages (numpy, matplotlib, pytest): never the pyenv shim.
set(SPH_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with Debian's numpy/matplotlib/pytest")

add_library(sph_warnings INTERFACE)
target_compile_options(sph_warnings INTERFACE -Wall -Wextra -Wpedantic)
# IEEE semantics stay (the stability monitor tests for NaN); only errno for
# sqrt/pow is dropped, which lets sqrt inline without a branch.
target_compile_options(sph_warnings INTERFACE -fno-math-errno)
# Nothing here traps on a floating-point exception, so the compiler may evaluate both sides
# of a conditional (the kernel's max(0, 1 - q/2), a phase's select): without it GCC cannot
# if-convert the pair loops on a machine without masked vector operations (AVX2), and they
# ran scalar there (docs/performance.md, "The pair loop was scalar on AVX2"). Results change
# only in the order the vector lanes sum; NaN and infinity propagate as before.
target_compile_options(sph_warnings INTERFACE -fno-trapping-math)
if(SPH_NATIVE AND NOT SPH_SANITIZE)
  target_compile_options(sph_warnings INTERFACE -march=native)
endif()
if(SPH_SANITIZE)
  # No recovery: undefined behaviour fails the test that meets it.
  # -Wmaybe-uninitialized: at the preset's -O1, GCC 12 flags libstdc++'s own std::regex
  # (std::function inside _NFA) under the sanitizers, a false positive of the headers.
  target_compile_options(sph_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                -fno-omit-frame-pointer -Wno-maybe-uninitialized)
  target_link_options(sph_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

add_subdirectory(solver)
add_subdirectory(verification)

if(SPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
