// The cell grid finds exactly the pairs that brute force finds (minimum image
// on periodic axes), including particles exactly on cell edges.

#include <catch2/catch.hpp>
#include <algorithm>
#include <random>
#include <set>

#include "sph/cell_grid.hpp"

using namespace sph;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet brute_force(const std::vector<Vec2>& x, const Box<2>& box, std::array<bool, 2> periodic,
                    double radius) {
  PairSet pairs;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = 0; j < x.size(); ++j) {
      Vec2 d = x[i] - x[j];
      for (int a = 0; a < 2; ++a)
        if (periodic[a]) {
          const double L = box.length(a);
          if (d[a] > 0.5 * L) d[a] -= L;
          if (d[a] < -0.5 * L) d[a] += L;
        }
      if (norm2(d) < radius * radius) pairs.insert({i, j});
    }
  return pairs;
}

PairSet with_grid(const std::vector<Vec2>& x, const Box<2>& box, std::array<bool, 2> periodic,
                  double radius) {
  CellGrid<2> grid(box, radius, periodic);
  grid.build(x.data(), x.size());
  PairSet pairs;
  std::array<NeighbourRange<2>, CellGrid<2>::max_ranges> ranges;
  for (std::size_t c = 0; c < grid.cell_count(); ++c) {
    const int n = grid.neighbour_ranges(c, ranges);
    for (std::uint32_t k = grid.cell_begin(c); k < grid.cell_end(c); ++k) {
      const std::uint32_t i = grid.order()[k];
      for (int r = 0; r < n; ++r)
        for (std::uint32_t q = ranges[r].begin; q < ranges[r].end; ++q) {
          const std::uint32_t j = grid.order()[q];
          const Vec2 d = x[i] - (x[j] + ranges[r].shift);
          if (norm2(d) < radius * radius) {
            const bool fresh = pairs.insert({i, j}).second;
            REQUIRE(fresh);  // no pair visited twice
          }
        }
    }
  }
  return pairs;
}

}  // namespace

TEST_CASE("cell grid equals brute force, periodic and walled", "[cell_grid]") {
  const Box<2> box{Vec2{{0.0, -1.0}}, Vec2{{2.0, 1.5}}};
  const double radius = 0.3;  // 6 x 8 cells of width 1/3 and 0.3125
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 2.0), uy(-1.0, 1.5);
  std::vector<Vec2> x;
  for (int k = 0; k < 600; ++k) x.push_back(Vec2{{ux(rng), uy(rng)}});
  // Exactly on cell edges and on the low box faces, and pairs exactly at the radius.
  CellGrid<2> probe(box, radius, {true, true});
  for (int i = 0; i <= probe.cells(0); ++i)
    for (int j = 0; j < probe.cells(1); ++j) {
      const double xe = std::min(i * probe.cell_size(0), 2.0 - 1e-12);
      x.push_back(Vec2{{xe, -1.0 + j * probe.cell_size(1)}});
    }
  x.push_back(Vec2{{1.0, 0.0}});
  x.push_back(Vec2{{1.3, 0.0}});

  for (auto periodic : {std::array<bool, 2>{false, false}, std::array<bool, 2>{true, false},
                        std::array<bool, 2>{false, true}, std::array<bool, 2>{true, true}}) {
    INFO("periodic x " << periodic[0] << ", y " << periodic[1]);
    const PairSet expected = brute_force(x, box, periodic, radius);
    const PairSet found = with_grid(x, box, periodic, radius);
    CHECK(found.size() == expected.size());
    CHECK(found == expected);
  }
}

TEST_CASE("cell grid order is a stable sort by cell", "[cell_grid]") {
  const Box<2> box{Vec2{{0.0, 0.0}}, Vec2{{1.0, 1.0}}};
  CellGrid<2> grid(box, 0.25, {false, false});
  std::vector<Vec2> x = {Vec2{{0.9, 0.9}}, Vec2{{0.1, 0.1}}, Vec2{{0.95, 0.95}}, Vec2{{0.12, 0.1}}};
  grid.build(x.data(), x.size());
  const auto& o = grid.order();
  CHECK(std::vector<std::uint32_t>(o.begin(), o.end()) == std::vector<std::uint32_t>{1, 3, 0, 2});
  // The compact neighbour list decodes fixed chunks that may run past the last range.
  for (std::size_t k = 0; k < CellGrid<2>::order_padding; ++k) CHECK(o.data()[o.size() + k] == 0u);
  const std::vector<std::uint32_t> cells(grid.cell_of().begin(), grid.cell_of().end());
  CHECK(cells == std::vector<std::uint32_t>{15, 0, 15, 0});
}

TEST_CASE("a periodic axis shorter than three cells is rejected", "[cell_grid]") {
  const Box<2> box{Vec2{{0.0, 0.0}}, Vec2{{0.5, 1.0}}};
  CHECK_THROWS_AS(CellGrid<2>(box, 0.2, {true, false}), std::invalid_argument);
}
