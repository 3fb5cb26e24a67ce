#pragma once
// How much memory a run will need, from its particle count before anything is
// allocated, and how much this machine has: a case that cannot fit is refused
// as bad input instead of growing until the allocator gives up.
//
// The estimate counts the arrays that the solver, the output and the probes
// hold per particle (memory.cpp lists them), with std::vector's growth slack;
// tests/python/test_faults.py checks it against the peak memory of real runs.

#include <cstddef>
#include <string>

#include "sph/physics.hpp"

namespace sph {

struct MemoryEstimate {
  double fluid = 0.0, ghosts = 0.0;  // particles
  double neighbours = 0.0;           // list entries per fluid particle
  double fixed = 0.0;                // code, libraries, stacks: independent of the case
  double bytes = 0.0;                // everything, the fixed part included
  double bytes_per_particle() const { return fluid > 0.0 ? bytes / fluid : 0.0; }
};

// `fluid` particles and at most `ghosts` mirror particles with the configuration's
// kernel, h/dx, terms and integrator; `tags` per-particle scene tags.
MemoryEstimate estimate_memory(const PhysicsConfig<2>& config, double fluid, double ghosts,
                               std::size_t tags = 2);

// The mirror particles of a box lx x ly filled with spacing dx, if every side
// were a wall: the fluid within the list radius of a side, plus the corners.
double ghost_bound(const PhysicsConfig<2>& config, double lx, double ly);

// "" when `fluid` particles (with at most `ghosts` mirror particles, and
// `extra_bytes` besides) fit into this machine's memory; else what they need
// and what there is, for a message.
std::string memory_shortfall(const PhysicsConfig<2>& config, double fluid, double ghosts,
                             double extra_bytes = 0.0);

// Bytes this process may use: the machine's memory, or less if a cgroup limit
// or an address-space / data rlimit says so.
double machine_memory_bytes();

// The peak resident set of this process since its exec (VmHWM of /proc/self/status),
// or -1 where that is not available. Unlike getrusage's ru_maxrss it does not include
// the memory of the process that forked this one.
double peak_resident_bytes();

// Makes this process's read-only file mappings (its code and read-only data, and its
// libraries') resident, so that a measurement's peak counts only the memory the case
// itself adds. Returns the growth of the file-backed resident set it caused, in bytes
// (-1 where /proc is missing).
double make_program_resident();

// The file-backed part of this process's resident set (RssFile of /proc/self/status),
// or -1 where that is not available.
double resident_file_bytes();

// "23.5 GiB", "420 TiB": for messages.
std::string format_bytes(double bytes);

}  // namespace sph
