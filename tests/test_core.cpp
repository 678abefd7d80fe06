#include <catch2/catch.hpp>

#include "core/errors.hpp"
#include "core/timer.hpp"

using namespace mlsale;

TEST_CASE("error classes map to distinct exit codes", "[core]") {
  CHECK(ConfigError("x").exit_code() == 2);
  CHECK(IoError("x").exit_code() == 3);
  CHECK(GeometryError("x").exit_code() == 4);
  CHECK(NumericalError("x").exit_code() == 5);
  CHECK(Error("x").exit_code() == 1);
}

TEST_CASE("cpu timer advances", "[core]") {
  double t0 = cpu_seconds();
  volatile double s = 0;
  for (int i = 0; i < 2000000; ++i) s = s + 1e-9 * i;
  CHECK(cpu_seconds() > t0);
}
