#pragma once
// Result files, each written atomically (to a temporary name in the same
// folder, flushed to the disk, then renamed), so a killed run never leaves a
// half-written file, and a renamed file survives a crash of the machine too.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

// An environment fault while writing results (an unwritable folder, a full
// disk): the run ends with status "error" and exit code 3; never an abort.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputError naming the file and the system's reason; the temporary
// is removed on failure, so a full disk is not filled further by it.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// The temporary name of `path` for this process: DIR/.NAME.tmpPID.
std::filesystem::path temporary_name(const std::filesystem::path& path);

// Allocates `bytes` of disk for the temporary of `path` now, so that the file
// can still be written when the disk has filled up meanwhile (write_file_atomically
// truncates it, which frees that space for its own write). OutputError if the
// disk has not even that.
void reserve_space(const std::filesystem::path& path, std::size_t bytes);

// Removes the temporaries of result files (.NAME.tmpPID of scene.toml,
// diagnostics.csv, summary.json, checkpoint.bin, frames.pvd, frame_N.vtu) that a
// killed run left in `dir`; returns how many.
std::size_t remove_orphan_temporaries(const std::filesystem::path& dir);

// One point-data array of a VTU frame.
struct FrameField {
  std::string name;
  int components = 1;              // 1 or 3
  std::vector<double> values;      // components * points, point-major
};

// An unstructured grid of points (one vertex cell per point) in VTK XML with
// raw appended binary data (UInt64 headers, Float64 arrays), as ParaView and
// meshio read it. `points` holds 3 coordinates per point.
std::string vtu_document(const std::vector<double>& points, const std::vector<FrameField>& fields);

// The ParaView collection that lists the frames with their times.
struct FrameEntry {
  double time;
  std::string file;  // relative to the .pvd
};
std::string pvd_document(const std::vector<FrameEntry>& frames);

}  // namespace sph
