# sph_run: runs a scene and writes its result folder.
add_library(sph_run
  src/run.cpp
  src/diagnostics.cpp
  src/output.cpp
)
target_include_directories(sph_run PUBLIC include)
target_link_libraries(sph_run PUBLIC sph_scenes PRIVATE sph_warnings)
