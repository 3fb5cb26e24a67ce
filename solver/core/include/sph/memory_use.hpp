#pragma once
// What the solver's arrays hold, by owner: allocated capacity, so a figure is
// what the process pays for, not what is in use this step.

#include <cstddef>
#include <string>
#include <vector>

namespace sph {

struct MemoryUse {
  std::string owner;
  std::size_t bytes = 0;
};

template <class T>
std::size_t bytes_of(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

template <class... V>
std::size_t bytes_of(const V&... v) {
  return (bytes_of(v) + ...);
}

// Resizes an array whose contents are about to be overwritten. Growing past its
// capacity frees the old block before the new one is taken, so the peak holds one
// block, not both, and leaves an eighth to spare instead of a plain resize's doubling.
template <class T>
void resize_discarding(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    v = std::vector<T>();
    v.reserve(n + n / 8);
  }
  v.resize(n);
}

}  // namespace sph
