// Both neighbour-list storages hold exactly the pairs brute force finds, with the
// periodic image each pair is seen through, in the same order (so every sum over
// them is bitwise the same), at every entry width of the compact storage, and
// keep_if drops the same entries from both.

#include <catch2/catch.hpp>
#include <algorithm>
#include <random>
#include <vector>

#include "sph/neighbour_list.hpp"

using namespace sph;

namespace {

struct Cloud {
  Box<2> box;
  std::array<bool, 2> periodic;
  std::vector<Vec2> x;
};

Cloud random_cloud(std::size_t n, std::array<bool, 2> periodic, unsigned seed) {
  Cloud c{Box<2>{Vec2{{0.0, 0.0}}, Vec2{{2.0, 1.0}}}, periodic, {}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) c.x.push_back(Vec2{{2.0 * u(rng), u(rng)}});
  return c;
}

using Lists = std::vector<std::vector<std::uint32_t>>;

Lists entries_of(const NeighbourList<2>& list) {
  Lists out(list.targets());
  auto read = list.reader();
  for (std::size_t i = 0; i < list.targets(); ++i) {
    const auto e = read(i);
    out[i].assign(e.begin(), e.end());
  }
  return out;
}

// The sources of target i within `radius` through the image x_j + shift, sorted.
std::vector<std::pair<std::uint32_t, int>> brute_force(const Cloud& c, std::size_t i, double radius,
                                                       const NeighbourList<2>& list) {
  std::vector<std::pair<std::uint32_t, int>> found;
  for (std::uint32_t j = 0; j < c.x.size(); ++j)
    for (int code = 0; code < NeighbourList<2>::max_shifts; ++code) {
      const Vec2 s = list.shifts()[code];
      if ((s[0] != 0.0 && !c.periodic[0]) || (s[1] != 0.0 && !c.periodic[1])) continue;
      if (norm2(c.x[i] - (c.x[j] + s)) < radius * radius) found.push_back({j, code});
    }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace

TEST_CASE("neighbour list: both storages equal brute force, in the same order",
          "[neighbour_list]") {
  for (const std::array<bool, 2> periodic : {std::array{false, false}, std::array{true, true},
                                             std::array{true, false}}) {
    const Cloud c = random_cloud(1500, periodic, 7);
    const double radius = 0.09;
    CellGrid<2> grid(c.box, radius, periodic);
    grid.build(c.x.data(), c.x.size());
    const std::size_t targets = 1000;  // the rest are sources only, as mirror particles are
    NeighbourList<2> indices, compact;
    indices.build(grid, c.x.data(), targets, radius, NeighbourStorage::indices);
    compact.build(grid, c.x.data(), targets, radius, NeighbourStorage::compact);
    CHECK(compact.entry_bytes() == 1);
    CHECK(compact.size() == indices.size());
    CHECK(compact.bytes() < indices.bytes());
    const Lists a = entries_of(indices), b = entries_of(compact);
    REQUIRE(a == b);
    for (std::size_t i = 0; i < targets; ++i) {
      std::vector<std::pair<std::uint32_t, int>> listed;
      for (const std::uint32_t e : a[i])
        listed.push_back({NeighbourList<2>::index(e), static_cast<int>(NeighbourList<2>::code(e))});
      std::sort(listed.begin(), listed.end());
      REQUIRE(listed == brute_force(c, i, radius, indices));
    }
  }
}

TEST_CASE("neighbour list: wider compact entries where a row range is long", "[neighbour_list]") {
  // One cell per axis: every target sweeps one range of all the particles.
  for (const auto& [n, width] : {std::pair<std::size_t, int>{600, 2}, {70000, 4}}) {
    const Cloud c = random_cloud(n, {false, false}, 11);
    CellGrid<2> grid(c.box, 2.0, c.periodic);
    grid.build(c.x.data(), c.x.size());
    NeighbourList<2> indices, compact;
    const std::size_t targets = 40;
    indices.build(grid, c.x.data(), targets, 0.1, NeighbourStorage::indices);
    compact.build(grid, c.x.data(), targets, 0.1, NeighbourStorage::compact);
    CHECK(compact.entry_bytes() == width);
    REQUIRE(entries_of(indices) == entries_of(compact));
  }
}

TEST_CASE("neighbour list: keep_if drops the same entries from both storages",
          "[neighbour_list]") {
  const Cloud c = random_cloud(1200, {true, false}, 3);
  CellGrid<2> grid(c.box, 0.1, c.periodic);
  grid.build(c.x.data(), c.x.size());
  NeighbourList<2> indices, compact;
  indices.build(grid, c.x.data(), 900, 0.1, NeighbourStorage::indices);
  compact.build(grid, c.x.data(), 900, 0.1, NeighbourStorage::compact);
  auto keep = [](std::size_t i, std::uint32_t e) { return (NeighbourList<2>::index(e) + i) % 3 != 0; };
  const Lists before = entries_of(indices);
  indices.keep_if(keep);
  compact.keep_if(keep);
  const Lists a = entries_of(indices);
  REQUIRE(a == entries_of(compact));
  CHECK(compact.size() == indices.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    std::vector<std::uint32_t> expected;
    for (const std::uint32_t e : before[i])
      if (keep(i, e)) expected.push_back(e);
    REQUIRE(a[i] == expected);
  }
}
