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

}  // namespace sph
