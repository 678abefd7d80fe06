// lib/parallel without MPI ranks (the unit tests run as one process): the Morton keys and
// owners, the halo levels of the neighbour graph, and the one-rank decomposition. The rank
// counts 1, 2 and 4 against the serial run are tests/cli/mpi_sameness.sh (tests/cli.cmake).
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>

#include "neighbors/neighbor_list.hpp"
#include "parallel/communicator.hpp"
#include "parallel/decomposition.hpp"

using namespace mlsale;
using namespace mlsale::parallel;

TEST_CASE("morton_keys interleave the cell coordinates (x in the lowest bit)", "[parallel]") {
  Box<2> box;  // unit square, cells of 1/4
  Eigen::Matrix<Real, 2, Eigen::Dynamic> x(2, 5);
  x << 0.1, 0.3, 0.1, 0.3, 0.6,  //
      0.1, 0.1, 0.3, 0.3, 0.1;
  const auto k = morton_keys<2>(box, x, 0.25);
  CHECK(k == std::vector<std::uint64_t>{0, 1, 2, 3, 4});
}

TEST_CASE("morton_owners cut the Z order into pieces of equal size", "[parallel]") {
  std::vector<std::uint64_t> keys(103);
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = (i * 37) % 101;  // shuffled, with ties
  const std::vector<int> owner = morton_owners(keys, 4);
  std::map<int, int> count;
  for (int o : owner) ++count[o];
  REQUIRE(count.size() == 4);
  for (const auto& [o, c] : count) CHECK((c == 25 || c == 26));
  // Contiguous in key order: a larger key never has a smaller owner.
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = 0; j < keys.size(); ++j)
      if (keys[i] < keys[j]) CHECK(owner[i] <= owner[j]);
}

TEST_CASE("halo_levels are neighbour-graph distances from the owned particles", "[parallel]") {
  // A periodic chain of 12 particles, each with its two neighbours; rank 1 owns 3..5.
  const int n = 12;
  std::vector<Index> offsets{0}, indices;
  for (int i = 0; i < n; ++i) {
    std::vector<Index> row{(i + n - 1) % n, i, (i + 1) % n};
    std::sort(row.begin(), row.end());
    indices.insert(indices.end(), row.begin(), row.end());
    offsets.push_back(static_cast<Index>(indices.size()));
  }
  std::vector<int> owner(n, 0);
  for (int i = 3; i < 6; ++i) owner[i] = 1;
  const std::vector<int> level = halo_levels(owner, offsets, indices, 2, 1);
  const std::vector<int> expected{-1, 2, 1, 0, 0, 0, 1, 2, -1, -1, -1, -1};
  CHECK(level == expected);
  // Across the periodic seam: rank 0's halo of particles 6..11 and 0..2 reaches 3 and 5.
  const std::vector<int> level0 = halo_levels(owner, offsets, indices, 1, 0);
  CHECK(level0[3] == 1);
  CHECK(level0[4] == -1);
  CHECK(level0[5] == 1);
}

TEST_CASE("one rank: every particle owned, no halo, exchange and gather are the identity",
          "[parallel]") {
  REQUIRE(world_size() == 1);
  Box<2> box;
  box.periodic = {true, true};
  const Index m = 8, n = m * m;
  Eigen::Matrix<Real, 2, Eigen::Dynamic> x(2, n);
  for (Index i = 0; i < n; ++i) x.col(i) << (i % m + 0.5) / m, (i / m + 0.5) / m;
  NeighborList<2> nl;
  nl.build(box, x, Eigen::VectorXd::Constant(n, 1.3 / m), 2.0, 0.0);
  const Decomposition dec(morton_owners(morton_keys<2>(box, x, 2.6 / m), 1), nl.offsets(),
                          nl.indices(), 2, 0, 1);
  CHECK(dec.owned_size() == n);
  CHECK(dec.halo_size() == 0);
  CHECK(dec.sent_per_exchange() == 0);
  std::vector<Real> v(static_cast<std::size_t>(2 * n));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.5 * static_cast<Real>(i);
  std::vector<Real> w = v, g;
  dec.exchange(w.data(), 2);
  CHECK(w == v);
  dec.gather_all(v.data(), 2, g);
  CHECK(g == v);
}
