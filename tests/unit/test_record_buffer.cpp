// The pair loop's one block for source records of either type (detail/record_buffer.hpp),
// and the growth of the other arrays that are overwritten at each rebuild (memory_use.hpp).

#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "sph/detail/record_buffer.hpp"
#include "sph/memory_use.hpp"

using sph::detail::RecordBuffer;

namespace {
struct Narrow {
  double x[2], u[2], w, P, rho, phase;  // 64 bytes, the common source record
};
struct Wide {
  double volume, gradient[2];
  double x[2], u[2], w, P, rho, phase;  // 88 bytes, with the delta-SPH fields
};
}  // namespace

TEST_CASE("one record block serves both record types without growing", "[record_buffer]") {
  RecordBuffer buffer;
  CHECK(buffer.bytes() == 0);
  const std::size_t n = 1000;
  auto wide = buffer.as<Wide>(n);
  REQUIRE(wide.size() == n);
  CHECK(reinterpret_cast<std::uintptr_t>(wide.data()) % 64 == 0);  // a cache line
  const std::size_t grown = n * sizeof(Wide) + n * sizeof(Wide) / 8;
  CHECK(buffer.bytes() == grown);
  for (std::size_t j = 0; j < n; ++j) wide[j].rho = static_cast<double>(j);
  CHECK(wide[n - 1].rho == static_cast<double>(n - 1));

  // The narrower records of the other part fit in the same block: no new allocation.
  auto narrow = buffer.as<Narrow>(n);
  CHECK(static_cast<const void*>(narrow.data()) == static_cast<const void*>(wide.data()));
  CHECK(buffer.bytes() == grown);

  // A count within the eighth to spare (mirror particles come and go) keeps the block too.
  auto more = buffer.as<Wide>(n + n / 10);
  CHECK(static_cast<const void*>(more.data()) == static_cast<const void*>(wide.data()));
  CHECK(buffer.bytes() == grown);

  // Beyond it the block grows, to the new request and its eighth.
  const std::size_t m = 2 * n;
  auto larger = buffer.as<Wide>(m);
  REQUIRE(larger.size() == m);
  CHECK(buffer.bytes() == m * sizeof(Wide) + m * sizeof(Wide) / 8);
  CHECK(reinterpret_cast<std::uintptr_t>(larger.data()) % 64 == 0);
}

TEST_CASE("an overwritten array grows by an eighth, not by doubling", "[record_buffer]") {
  std::vector<std::uint32_t> v(1000, 7u);
  const std::size_t before = v.capacity();
  sph::resize_discarding(v, 1001);  // a plain resize would take max(2 * 1000, 1001)
  CHECK(v.size() == 1001);
  CHECK(v.capacity() == 1001 + 1001 / 8);
  CHECK(v.capacity() < 2 * before);
  const std::size_t grown = v.capacity();
  sph::resize_discarding(v, 900);  // shrinking keeps the block
  CHECK(v.size() == 900);
  CHECK(v.capacity() == grown);
}
