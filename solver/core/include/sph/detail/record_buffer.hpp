#pragma once
// One block of memory for the pair loop's gathered source records, whatever their type:
// the momentum and the continuity parts gather different records (the latter with the
// delta-SPH fields), one after the other, and never both at once. Two vectors kept side by
// side held both, ~64 bytes a particle more than the wider alone.

#include <cstddef>
#include <memory>
#include <new>
#include <span>
#include <type_traits>

namespace sph::detail {

class RecordBuffer {
 public:
  // `n` records of type T, contents unspecified: the caller writes every one before it
  // reads any. Grows, with an eighth to spare for the mirror particles' count to vary, to
  // the largest request and keeps it (no allocation per step).
  template <class T>
  std::span<T> as(std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                  "records are plain data: their storage is reused between types");
    static_assert(alignof(T) <= alignment);
    const std::size_t need = n * sizeof(T);
    if (need > capacity_) {
      block_.reset();  // before the new block: the two are never held at once
      capacity_ = 0;
      const std::size_t grown = need + need / 8;
      block_.reset(static_cast<std::byte*>(::operator new(grown, std::align_val_t{alignment})));
      capacity_ = grown;
    }
    // Storage from an allocation function implicitly creates the records (C++20).
    return {std::launder(reinterpret_cast<T*>(block_.get())), n};
  }

  std::size_t bytes() const { return capacity_; }

 private:
  static constexpr std::size_t alignment = 64;  // a cache line
  struct Free {
    void operator()(std::byte* p) const { ::operator delete(p, std::align_val_t{alignment}); }
  };
  std::unique_ptr<std::byte, Free> block_;
  std::size_t capacity_ = 0;
};

}  // namespace sph::detail
