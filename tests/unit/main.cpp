#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "sph/schedule.hpp"

int main(int argc, char* argv[]) {
  sph::use_default_loop_schedule();  // the loops' deal as `sph` runs them
  return Catch::Session().run(argc, argv);
}
