#pragma once
// Binary state for checkpoints: what a run writes so that a continuation from
// it is bitwise identical to a run that was never interrupted. Values are
// stored as their bytes (doubles bit for bit), in the machine's byte order: a
// checkpoint is read back by the same build on the same kind of machine, not
// exchanged. Every read is bounds-checked, so a truncated or damaged file is a
// CheckpointError, never a crash.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace sph {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// FNV-1a, 64 bits: detects a changed scene or a damaged file (not an adversary).
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash = 0xcbf29ce484222325ull) {
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

class StateWriter {
 public:
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buffer_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void values(const std::vector<T>& v, std::size_t count) {  // the first `count` entries
    static_assert(std::is_trivially_copyable_v<T>);
    value<std::uint64_t>(count);
    buffer_.append(reinterpret_cast<const char*>(v.data()), count * sizeof(T));
  }
  template <class T>
  void values(const std::vector<T>& v) {
    values(v, v.size());
  }
  void text(std::string_view s) {
    value<std::uint64_t>(s.size());
    buffer_.append(s);
  }
  // A section name, checked on reading, so that a reader out of step fails at once.
  void tag(std::string_view name) { text(name); }

  const std::string& bytes() const { return buffer_; }
  std::string take() { return std::move(buffer_); }

 private:
  std::string buffer_;
};

class StateReader {
 public:
  explicit StateReader(std::string_view bytes) : bytes_(bytes) {}

  template <class T>
  T value() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  template <class T>
  void values(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto count = value<std::uint64_t>();
    if (count > remaining() / (sizeof(T) ? sizeof(T) : 1)) fail("a list longer than the file");
    v.resize(count);
    if (count) std::memcpy(v.data(), take(count * sizeof(T)), count * sizeof(T));
  }
  // Like values(), but the list must have `expected` entries.
  template <class T>
  void values(std::vector<T>& v, std::size_t expected, const char* what) {
    values(v);
    if (v.size() != expected)
      fail(std::string(what) + ": " + std::to_string(v.size()) + " entries, expected " +
           std::to_string(expected));
  }
  std::string text() {
    const auto n = value<std::uint64_t>();
    if (n > remaining()) fail("a text longer than the file");
    return std::string(take(n), n);
  }
  void tag(std::string_view name) {
    if (text() != name) fail("section '" + std::string(name) + "' not where expected");
  }

  std::size_t remaining() const { return bytes_.size() - offset_; }
  [[noreturn]] static void fail(const std::string& what) {
    throw CheckpointError("damaged or from another version: " + what);
  }

 private:
  const char* take(std::size_t n) {
    if (n > remaining()) fail("ends early");
    const char* p = bytes_.data() + offset_;
    offset_ += n;
    return p;
  }

  std::string_view bytes_;
  std::size_t offset_ = 0;
};

}  // namespace sph
