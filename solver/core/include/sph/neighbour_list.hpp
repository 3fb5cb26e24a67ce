#pragma once
// Neighbour list with a skin: for each target particle, the sources within
// `radius` (= kernel support + skin) at build time, found by a cell sweep.
// Reused by every pass until some particle has moved more than skin/2, so both
// passes of a Verlet step, and several steps, share one search. Entries of a
// target are in the cell-sweep order, so sums over them are deterministic.
//
// Storage is a bit mask, not a list of indices: the candidates of a target are
// the particles of its cell's neighbour ranges (the same for every target of a
// cell), and one bit per candidate says whether it is within the radius. With
// ~100 candidates of which ~35 are neighbours that is 16 bytes a particle instead
// of 140; `neighbours(i)` decodes the entries of one target, in the same order.
//
// An entry packs the source index (low 27 bits) with the code of its periodic
// image shift (high 5 bits): image position = x_j + shift(code).

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "sph/cell_grid.hpp"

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
    make_shift_table(grid.region());
    periodic_ = grid.any_periodic();
    order_.assign(grid.order().begin(), grid.order().end());
    const std::uint32_t* order = order_.data();
    const std::size_t cells = grid.cell_count();

    // The ranges of every cell that holds a target, in the cell sweep's order.
    range_offset_.assign(cells + 1, 0);
    std::vector<std::uint8_t> range_count(cells, 0);
#pragma omp parallel for schedule(static)
    for (std::size_t cell = 0; cell < cells; ++cell)
      if (holds_target(grid, cell, targets)) {
        std::array<NeighbourRange<D>, CellGrid<D>::max_ranges> ranges;
        range_count[cell] = static_cast<std::uint8_t>(grid.neighbour_ranges(cell, ranges));
      }
    for (std::size_t cell = 0; cell < cells; ++cell)
      range_offset_[cell + 1] = range_offset_[cell] + range_count[cell];
    ranges_.resize(range_offset_[cells]);
    target_cell_.resize(targets);
    std::vector<std::uint32_t> words(cells, 0);  // mask words per target of a cell
    std::uint32_t max_entries = 0;
#pragma omp parallel for schedule(static) reduction(max : max_entries)
    for (std::size_t cell = 0; cell < cells; ++cell) {
      if (range_count[cell] == 0) continue;
      std::array<NeighbourRange<D>, CellGrid<D>::max_ranges> ranges;
      const int n = grid.neighbour_ranges(cell, ranges);
      std::uint32_t candidates = 0;
      for (int r = 0; r < n; ++r) {
        ranges_[range_offset_[cell] + r] = {ranges[r].begin, ranges[r].end - ranges[r].begin,
                                            shift_code(ranges[r].shift) << index_bits};
        candidates += ranges[r].end - ranges[r].begin;
      }
      words[cell] = (candidates + 63) / 64;
      max_entries = std::max(max_entries, candidates);
      for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k)
        if (order[k] < targets) target_cell_[order[k]] = static_cast<std::uint32_t>(cell);
    }
    max_entries_ = max_entries;
    mask_offset_.resize(targets + 1);
    mask_offset_[0] = 0;
    for (std::size_t i = 0; i < targets; ++i)
      mask_offset_[i + 1] = mask_offset_[i] + words[target_cell_[i]];
    masks_.assign(mask_offset_[targets], 0);

#pragma omp parallel for schedule(dynamic, 8)
    for (std::size_t cell = 0; cell < cells; ++cell) {
      if (range_count[cell] == 0) continue;
      const Range* ranges = ranges_.data() + range_offset_[cell];
      const int n = range_count[cell];
      for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k) {
        const std::uint32_t i = order[k];
        if (i >= targets) continue;
        std::uint64_t* mask = masks_.data() + mask_offset_[i];
        std::uint32_t bit = 0;
        for (int r = 0; r < n; ++r) {
          const Vec<D> xi = x[i] - shifts_[ranges[r].code >> index_bits];
          for (std::uint32_t q = ranges[r].begin; q < ranges[r].begin + ranges[r].length; ++q, ++bit)
            if (norm2(xi - x[order[q]]) < radius2) mask[bit / 64] |= std::uint64_t(1) << (bit % 64);
        }
      }
    }
  }

  std::size_t targets() const { return target_cell_.size(); }
  // An upper bound on the entries of one target.
  std::uint32_t max_entries() const { return max_entries_; }

  // The entries of target i, in the cell-sweep order, decoded into a buffer of the
  // calling thread: valid until this thread's next call.
  std::span<const std::uint32_t> neighbours(std::size_t i) const {
    thread_local std::vector<std::uint32_t> buffer;
    if (buffer.size() < max_entries_) buffer.resize(max_entries_);
    return {buffer.data(), decode(i, buffer.data())};
  }
  std::uint32_t count(std::size_t i) const {
    std::uint32_t n = 0;
    for (std::uint32_t w = mask_offset_[i]; w < mask_offset_[i + 1]; ++w) n += std::popcount(masks_[w]);
    return n;
  }

  const Vec<D>* shifts() const { return shifts_.data(); }
  bool periodic() const { return periodic_; }
  std::size_t bytes() const {
    return order_.capacity() * 4 + range_offset_.capacity() * 4 + ranges_.capacity() * sizeof(Range) +
           target_cell_.capacity() * 4 + mask_offset_.capacity() * 4 + masks_.capacity() * 8;
  }

  static std::uint32_t index(std::uint32_t entry) { return entry & index_mask; }
  static std::uint32_t code(std::uint32_t entry) { return entry >> index_bits; }

 private:
  struct Range {
    std::uint32_t begin, length;  // into order_
    std::uint32_t code;           // the shift code, already in the entry's high bits
  };

  static bool holds_target(const CellGrid<D>& grid, std::size_t cell, std::size_t targets) {
    for (std::uint32_t k = grid.cell_begin(cell); k < grid.cell_end(cell); ++k)
      if (grid.order()[k] < targets) return true;
    return false;
  }

  // Bit b of the mask is candidate b of the cell's ranges, laid end to end.
  std::size_t decode(std::size_t i, std::uint32_t* out) const {
    const std::uint32_t cell = target_cell_[i];
    const Range* range = ranges_.data() + range_offset_[cell];
    std::uint32_t range_first_bit = 0, range_end_bit = range->length;
    std::size_t n = 0;
    const std::uint32_t first_word = mask_offset_[i], last_word = mask_offset_[i + 1];
    for (std::uint32_t w = first_word; w < last_word; ++w) {
      std::uint64_t bits = masks_[w];
      while (bits) {
        const std::uint32_t bit = (w - first_word) * 64 + static_cast<std::uint32_t>(std::countr_zero(bits));
        bits &= bits - 1;
        while (bit >= range_end_bit) {
          range_first_bit = range_end_bit;
          ++range;
          range_end_bit += range->length;
        }
        out[n++] = order_[range->begin + (bit - range_first_bit)] | range->code;
      }
    }
    return n;
  }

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
  std::uint32_t max_entries_ = 0;
  std::vector<std::uint32_t> order_;         // the grid's order at the build
  std::vector<std::uint32_t> range_offset_;  // per cell, into ranges_
  std::vector<Range> ranges_;
  std::vector<std::uint32_t> target_cell_;   // per target
  std::vector<std::uint32_t> mask_offset_;   // per target, into masks_ (64-bit words)
  std::vector<std::uint64_t> masks_;
  std::vector<Vec<D>> shifts_;
};

}  // namespace sph
