#pragma once
// How the neighbour loops deal fluid particles to threads (their `schedule(runtime)`).
// Static by default: each thread then reads mostly the particles whose gathered fields it
// wrote itself in the static gather before, which two threads on this project's AVX-512
// VM made 1.2-1.25 times faster than dynamic chunks of 64; on the AVX2 VM, whose cores did
// not keep the same pace, dynamic chunks were 10-15% faster (docs/performance.md).
// OMP_SCHEDULE, when set, wins. Which thread sums which particle never changes a result.

#include <omp.h>

#include <cstdlib>

namespace sph {

inline void use_default_loop_schedule() {
  if (std::getenv("OMP_SCHEDULE") == nullptr) omp_set_schedule(omp_sched_static, 0);
}

}  // namespace sph
