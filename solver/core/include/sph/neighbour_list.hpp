#pragma once
// Neighbour list with a skin: for each target particle, the sources within
// `radius` (= kernel support + skin) at build time, found by a cell sweep.
// Reused by every pass until some particle has moved more than skin/2, so both
// passes of a Verlet step, and several steps, share one search. Entries of a
// target are in the cell-sweep order, so sums over them are deterministic.
//
// An entry packs the source index (low 27 bits) with the code of its periodic
// image shift (high 5 bits): image position = x_j + shift(code).

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "sph/cell_grid.hpp"
#include "sph/memory_use.hpp"

namespace sph {

template <int D>
class NeighbourList {
 public:
  static constexpr int index_bits = 27;
  static constexpr std::uint32_t index_mask = (1u << index_bits) - 1;
  static constexpr int max_shifts = D == 2 ? 9 : 27;

  // Sources are all particles in the grid; targets are the first `targets` of them.
  void build(const CellGrid<D>& grid, const Vec<D>* x, std::size_t targets, double radius) {
    if (grid.order().size() >= (std::size_t(1) << index_bits))
      throw std::length_error("neighbour list: too many particles");
    const double radius2 = radius * radius;
    offset_.resize(targets + 1);
    make_shift_table(grid.region());
    periodic_ = grid.any_periodic();
    const std::uint32_t* order = grid.order().data();

    // Count, scan, fill: two sweeps, so the list is written in place and in order.
    for (int fill = 0; fill < 2; ++fill) {
      if (fill) {
        offset_[0] = 0;
        for (std::size_t i = 0; i < targets; ++i) offset_[i + 1] += offset_[i];
        entries_.resize(offset_[targets]);
      }
#pragma omp parallel for schedule(dynamic, 8)
      for (std::size_t cell = 0; cell < grid.cell_count(); ++cell) {
        const std::uint32_t first = grid.cell_begin(cell), last = grid.cell_end(cell);
        if (first == last) continue;
        std::array<NeighbourRange<D>, CellGrid<D>::max_ranges> ranges;
        const int n = grid.neighbour_ranges(cell, ranges);
        std::array<std::uint32_t, CellGrid<D>::max_ranges> codes;
        for (int r = 0; r < n; ++r) codes[r] = shift_code(ranges[r].shift) << index_bits;

        for (std::uint32_t k = first; k < last; ++k) {
          const std::uint32_t i = order[k];
          if (i >= targets) continue;
          std::uint32_t count = 0;
          std::uint32_t* out = fill ? entries_.data() + offset_[i] : nullptr;
          for (int r = 0; r < n; ++r) {
            const Vec<D> xi = x[i] - ranges[r].shift;
            for (std::uint32_t q = ranges[r].begin; q < ranges[r].end; ++q) {
              const std::uint32_t j = order[q];
              if (norm2(xi - x[j]) < radius2) {
                if (fill) out[count] = j | codes[r];
                ++count;
              }
            }
          }
          if (!fill) offset_[i + 1] = count;
        }
      }
    }
  }

  // Drops the entries for which keep(target, entry) is false, keeping the order
  // of the others (dummy walls: each fluid particle keeps only the wall state
  // of its own phase). Sequential and in place: deterministic, no allocation.
  template <class Keep>
  void keep_if(Keep keep) {
    std::uint32_t out = 0;
    for (std::size_t i = 0; i + 1 < offset_.size(); ++i) {
      const std::uint32_t first = offset_[i], last = offset_[i + 1];
      offset_[i] = out;
      for (std::uint32_t e = first; e < last; ++e)
        if (keep(i, entries_[e])) entries_[out++] = entries_[e];
    }
    if (!offset_.empty()) offset_.back() = out;
    entries_.resize(out);
  }

  std::size_t targets() const { return offset_.empty() ? 0 : offset_.size() - 1; }
  // The entries of target i, in the cell-sweep order.
  std::span<const std::uint32_t> neighbours(std::size_t i) const {
    return {entries_.data() + offset_[i], offset_[i + 1] - offset_[i]};
  }
  std::uint32_t count(std::size_t i) const { return offset_[i + 1] - offset_[i]; }
  std::size_t size() const { return entries_.size(); }
  std::size_t bytes() const { return bytes_of(offset_, entries_) + bytes_of(shifts_); }
  const Vec<D>* shifts() const { return shifts_.data(); }
  bool periodic() const { return periodic_; }

  static std::uint32_t index(std::uint32_t entry) { return entry & index_mask; }
  static std::uint32_t code(std::uint32_t entry) { return entry >> index_bits; }

 private:
  // Shift k_a L_a along each axis, k_a in {-1, 0, 1}: code = sum (k_a + 1) 3^a.
  void make_shift_table(const Box<D>& region) {
    periodic_ = false;
    int combinations = 1;
    for (int a = 0; a < D; ++a) {
      combinations *= 3;
      length_[a] = region.length(a);
    }
    shifts_.assign(combinations, Vec<D>{});
    for (int c = 0; c < combinations; ++c) {
      int rest = c;
      for (int a = 0; a < D; ++a) {
        shifts_[c][a] = (rest % 3 - 1) * length_[a];
        rest /= 3;
      }
    }
  }
  std::uint32_t shift_code(const Vec<D>& s) const {
    std::uint32_t code = 0, weight = 1;
    for (int a = 0; a < D; ++a) {
      const double k = s[a] / length_[a];
      code += static_cast<std::uint32_t>((k > 0.5) - (k < -0.5) + 1) * weight;
      weight *= 3;
    }
    return code;
  }

  std::array<double, D> length_{};
  bool periodic_ = false;
  std::vector<std::uint32_t> offset_, entries_;
  std::vector<Vec<D>> shifts_;
};

}  // namespace sph
