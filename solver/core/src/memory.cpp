#include "sph/memory.hpp"

#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>

#include "sph/formulations/formulation.hpp"

namespace sph {
namespace {

// The list holds every source within radius rho (in dx) of a particle: on a
// lattice, at most the cells whose centres lie within rho + sqrt(2)/2.
double neighbours_within(double rho) {
  const double r = rho + 0.5 * std::numbers::sqrt2;
  return std::numbers::pi * r * r;
}

double list_radius(const PhysicsConfig<2>& c) {
  return c.interaction_support() + c.neighbour_skin * c.h;
}

// Code, libraries, thread stacks and malloc arenas of a few threads.
constexpr double fixed_bytes = 256.0 * 1024 * 1024;

}  // namespace

MemoryEstimate estimate_memory(const PhysicsConfig<2>& c, double n, double g, std::size_t tags) {
  MemoryEstimate e;
  e.fluid = n;
  e.ghosts = g;
  e.neighbours = neighbours_within(list_radius(c) / c.dx);
  const double t = static_cast<double>(tags);
  // Bytes per fluid particle. Arrays filled by push_back may hold twice their size.
  double fluid = 0.0;
  fluid += 57.0 * 2.0;     // position, velocity, density, pressure, mass, phase: reserved for 2n
  fluid += 4.0 * 2.0;      // id
  fluid += 8.0 * 2.0 * t;  // scene tags
  fluid += 16.0;           // positions at the last list build (the reorder buffer meanwhile)
  fluid += 24.0 + (c.xsph() ? 16.0 : 0.0);  // rates
  fluid += c.density_reinit != DensityReinit::None ? 8.0 : 0.0;
  fluid += 4.0;                       // mirror offsets
  if (c.neighbour_storage == NeighbourStorage::compact) {
    // An offset (4 bytes; the cells and the order are the grid's, read in place), a count
    // per row range, then one position per entry: a byte while a row of three cells, ~3
    // (r/dx)^2 particles with a third more for compression, stays below 256.
    const double row = 3.0 * std::pow(list_radius(c) / c.dx, 2) * 4.0 / 3.0;
    fluid += 4.0 + 3.0 + (row < 256.0 ? 1.0 : 2.0) * e.neighbours;
  } else {
    fluid += 4.0 + 4.0 * e.neighbours;  // neighbour list
  }
  fluid += c.integrator == "rk4" ? 80.0 : c.integrator == "predictor_corrector" ? 40.0 : 16.0;
  // A frame in memory: its arrays, then the appended blob and the document that holds it.
  fluid += 80.0 + 8.0 * t + 17.0 + 2.0 * (121.0 + 8.0 * t);
  fluid += 80.0;  // probes: a colour-field snapshot and its grid, contour grids at dx/2
  // Per particle of fluid or mirror: the cell grid, the pair loop's gathered fields (32
  // bytes, 64 with delta-SPH's fields, the default density diffusion; the block keeps
  // an eighth to spare), the CSF, the full viscous stress's record.
  const FormulationEntry* f = find_formulation(c.formulation);
  const bool number_density = f && f->traits.number_density;
  const bool gradient_fields = c.density_diffusion_on() &&
                               c.density_diffusion_model == DensityDiffusionModel::Antuono;
  const double record = (gradient_fields ? 64.0 : 32.0) * 9.0 / 8.0;
  const bool csf = c.surface_tension_on() && !c.cohesion();
  double any = 8.0 + record + (csf ? 48.0 : 0.0) + (c.full_viscous_stress() ? 80.0 : 0.0);
  // What some formulations add: sigma of every particle, the light phase's position shift.
  if (number_density) any += 8.0;
  if (f && f->traits.light_phase_transport_velocity) fluid += 16.0;
  e.fixed = fixed_bytes;
  e.bytes = fixed_bytes + n * (fluid + any) + g * (57.0 + any + 5.0);
  return e;
}

double ghost_bound(const PhysicsConfig<2>& c, double lx, double ly) {
  const double r = list_radius(c);
  return (2.0 * (lx + ly) * r + 4.0 * r * r) / (c.dx * c.dx);
}

// The value of `key` (e.g. "VmHWM:") in a /proc file of "key value kB" lines, in bytes;
// -1 if the file or the key is missing.
static double proc_kib_as_bytes(const char* path, std::string_view key) {
  std::ifstream in(path);
  std::string k;
  while (in >> k) {
    if (k == key) {
      double kib = 0.0;
      return in >> kib ? kib * 1024.0 : -1.0;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return -1.0;
}

double peak_resident_bytes() { return proc_kib_as_bytes("/proc/self/status", "VmHWM:"); }

double resident_file_bytes() {
  return proc_kib_as_bytes("/proc/self/status", "RssFile:");
}

// Where make_program_resident's fallback puts what it reads, so the reads stay.
static volatile unsigned char page_read_sink = 0;

double make_program_resident() {
  const double before = resident_file_bytes();
  std::ifstream maps("/proc/self/maps");
  if (!maps || before < 0.0) return -1.0;
  std::string line;
  while (std::getline(maps, line)) {
    // "begin-end perms offset dev inode path": a file's mapping has an inode and a path.
    std::istringstream fields(line);
    std::string range, perms, offset, device, path;
    unsigned long inode = 0;
    if (!(fields >> range >> perms >> offset >> device >> inode >> path)) continue;
    if (inode == 0 || perms.size() < 3 || perms[0] != 'r' || perms[1] == 'w' || path[0] != '/')
      continue;
    const auto dash = range.find('-');
    const std::uintptr_t begin = std::stoul(range.substr(0, dash), nullptr, 16);
    const std::uintptr_t end = std::stoul(range.substr(dash + 1), nullptr, 16);
    // Populates the page tables without reading past a file's end (which would fault).
    // A kernel older than 5.14 refuses it; then the code's pages are read one by one (an
    // executable segment lies inside its file).
    if (madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_READ) != 0 &&
        perms[2] == 'x') {
      for (std::uintptr_t a = begin; a < end; a += 4096)
        page_read_sink = page_read_sink ^ *reinterpret_cast<const volatile unsigned char*>(a);
    }
  }
  return resident_file_bytes() - before;
}

double machine_memory_bytes() {
  const double total = proc_kib_as_bytes("/proc/meminfo", "MemTotal:");
  double bytes = total > 0.0 ? total : std::numeric_limits<double>::infinity();
  // cgroup v2, then v1: a container may be given less than the machine.
  for (const char* f :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(f);
    double limit = 0.0;
    if (in >> limit && limit > 0.0) bytes = std::min(bytes, limit);
  }
  for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit r{};
    if (getrlimit(resource, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
      bytes = std::min(bytes, static_cast<double>(r.rlim_cur));
  }
  return bytes;
}

std::string memory_shortfall(const PhysicsConfig<2>& c, double n, double ghosts, double extra) {
  const double available = machine_memory_bytes();
  const MemoryEstimate e = estimate_memory(c, n, ghosts);
  const double needed = e.bytes + extra;
  if (std::isfinite(needed) && needed <= available) return "";
  const double room = (available - e.fixed - extra) / std::max(e.bytes_per_particle(), 1.0);
  return fmt::format(
      "the case would hold {:.3g} particles and need about {} of memory; this machine has {} "
      "(room for about {:.2g} particles of this case)",
      n, format_bytes(needed), format_bytes(available), std::max(room, 0.0));
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  if (u == 6 && bytes >= 1024.0) return fmt::format("{:.2g} {}", bytes, units[u]);
  return fmt::format("{:.3g} {}", bytes, units[u]);
}

}  // namespace sph
