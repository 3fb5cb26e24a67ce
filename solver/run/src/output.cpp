#include "sph/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <regex>

namespace sph {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, int error) {
  throw OutputError(fmt::format("cannot write {}: {}", path.string(), std::strerror(error)));
}

// Writes everything, retrying after a signal; false with errno set otherwise.
bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  return path.parent_path() /
         fmt::format(".{}.tmp{}", path.filename().string(), static_cast<long>(::getpid()));
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  const auto tmp = temporary_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, errno);
  // fsync: the data is on the disk before the name points to it (a crash of
  // the machine leaves the old file or the new one, never an empty one).
  if (!write_all(fd, contents.data(), contents.size()) || ::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, error);
  }
  if (::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    fail(path, error);
  }
}

void reserve_space(const std::filesystem::path& path, std::size_t bytes) {
  const auto tmp = temporary_name(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, errno);
  int error = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes));
  if (error == EOPNOTSUPP || error == EINVAL) {  // a filesystem without it: write the bytes
    const std::string zeros(bytes, '\0');
    error = write_all(fd, zeros.data(), zeros.size()) && ::fsync(fd) == 0 ? 0 : errno;
  }
  ::close(fd);
  if (error != 0) {
    ::unlink(tmp.c_str());
    fail(path, error);
  }
}

std::size_t remove_orphan_temporaries(const std::filesystem::path& dir) {
  static const std::regex orphan(
      R"(\.(scene\.toml|diagnostics\.csv|summary\.json|checkpoint\.bin|frames\.pvd|frame_[0-9]+\.vtu)\.tmp[0-9]+)");
  std::size_t removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code remove_ec;
    if (std::regex_match(it->path().filename().string(), orphan) &&
        std::filesystem::remove(it->path(), remove_ec))
      ++removed;
  }
  return removed;
}

namespace {

void append_block(std::string& blob, const void* data, std::uint64_t bytes) {
  const auto* header = reinterpret_cast<const char*>(&bytes);
  blob.append(header, sizeof bytes);
  blob.append(static_cast<const char*>(data), bytes);
}

}  // namespace

std::string vtu_document(const std::vector<double>& points, const std::vector<FrameField>& fields) {
  const std::size_t n = points.size() / 3;
  std::vector<std::int64_t> connectivity(n), offsets(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  std::string xml, blob;
  std::uint64_t offset = 0;
  auto array = [&](const char* type, const std::string& name, int components, const void* data,
                   std::uint64_t bytes) {
    xml += fmt::format(
        "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
        "offset=\"{}\"/>\n",
        type, name, components, offset);
    append_block(blob, data, bytes);
    offset += sizeof(std::uint64_t) + bytes;
  };

  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n";
  xml += "  <UnstructuredGrid>\n";
  xml += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  xml += "      <PointData>\n";
  for (const auto& f : fields)
    array("Float64", f.name, f.components, f.values.data(), f.values.size() * sizeof(double));
  xml += "      </PointData>\n      <Points>\n";
  array("Float64", "Points", 3, points.data(), points.size() * sizeof(double));
  xml += "      </Points>\n      <Cells>\n";
  array("Int64", "connectivity", 1, connectivity.data(), n * sizeof(std::int64_t));
  array("Int64", "offsets", 1, offsets.data(), n * sizeof(std::int64_t));
  array("UInt8", "types", 1, types.data(), n);
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";
  xml += blob;
  xml += "\n  </AppendedData>\n</VTKFile>\n";
  return xml;
}

std::string pvd_document(const std::vector<FrameEntry>& frames) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& f : frames)
    s += fmt::format("    <DataSet timestep=\"{:.10g}\" part=\"0\" file=\"{}\"/>\n", f.time, f.file);
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

}  // namespace sph
