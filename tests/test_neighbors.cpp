#include <catch2/catch.hpp>
#include <random>
#include <set>

#include "core/errors.hpp"
#include "neighbors/neighbor_list.hpp"

using namespace mlsale;

namespace {
template <int Dim>
void check_against_brute_force(bool periodic, bool variable_h, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const Index n = 700;
  Box<Dim> box;
  for (int k = 0; k < Dim; ++k) {
    box.hi[k] = 1 + 0.3 * k;
    box.periodic[k] = periodic;
  }
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> x(Dim, n);
  Eigen::VectorXd h(n);
  for (Index i = 0; i < n; ++i) {
    for (int k = 0; k < Dim; ++k) x(k, i) = box.lo[k] + u(rng) * (box.hi[k] - box.lo[k]);
    h[i] = variable_h ? 0.03 + 0.05 * u(rng) : 0.06;
  }
  const Real kappa = 2, skin = 0.01;
  NeighborList<Dim> nl;
  nl.build(box, x, h, kappa, skin);
  Index pairs = 0;
  for (Index i = 0; i < n; ++i) {
    std::set<Index> expect;
    for (Index j = 0; j < n; ++j) {
      const Real r = kappa * std::max(h[i], h[j]) + skin;
      if (box.displacement(x.col(i), x.col(j)).squaredNorm() < r * r) expect.insert(j);
    }
    std::set<Index> got;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) got.insert(nl.neighbor(k));
    REQUIRE(got == expect);
    REQUIRE(static_cast<Index>(got.size()) == nl.end(i) - nl.begin(i));  // no duplicates
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      REQUIRE(nl.neighbor(nl.reverse(k)) == i);  // symmetric with a reverse map
      if (k > nl.begin(i)) REQUIRE(nl.neighbor(k) > nl.neighbor(k - 1));  // sorted rows
    }
    pairs += static_cast<Index>(got.size());
  }
  CHECK(pairs == nl.pairs());
}
}  // namespace

TEST_CASE("neighbour search equals brute force", "[neighbors]") {
  for (bool periodic : {false, true})
    for (bool vh : {false, true}) {
      INFO("periodic " << periodic << " variable h " << vh);
      check_against_brute_force<2>(periodic, vh, 11);
      check_against_brute_force<3>(periodic, vh, 12);
      check_against_brute_force<1>(periodic, vh, 13);
    }
}

TEST_CASE("Verlet skin: rebuild only after moving more than half the skin", "[neighbors]") {
  Box<2> box;
  box.periodic = {true, true};
  Eigen::Matrix<Real, 2, Eigen::Dynamic> x(2, 50);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (Index i = 0; i < 50; ++i) x.col(i) << u(rng), u(rng);
  Eigen::VectorXd h = Eigen::VectorXd::Constant(50, 0.05);
  NeighborList<2> nl;
  nl.build(box, x, h, 2, 0.02);
  auto y = x;
  y(0, 3) += 0.009;
  CHECK_FALSE(nl.needs_rebuild(y));
  y(0, 3) += 0.002;
  CHECK(nl.needs_rebuild(y));
  // across the periodic seam the displacement is the minimum image
  auto z = x;
  z(0, 5) = 0.9995;
  x(0, 5) = 0.0005;
  nl.build(box, x, h, 2, 0.02);
  CHECK_FALSE(nl.needs_rebuild(z));
}

TEST_CASE("radius too large for the periodic box is a geometry error", "[neighbors]") {
  Box<2> box;
  box.periodic = {true, true};
  Eigen::Matrix<Real, 2, Eigen::Dynamic> x = Eigen::Matrix<Real, 2, Eigen::Dynamic>::Zero(2, 4);
  Eigen::VectorXd h = Eigen::VectorXd::Constant(4, 0.3);
  NeighborList<2> nl;
  CHECK_THROWS_AS(nl.build(box, x, h, 2, 0), GeometryError);
}
