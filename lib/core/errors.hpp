#pragma once
// Exception hierarchy. Library code throws; drivers turn each class into a documented exit code
// (docs/exit-codes.md). Messages name the thing and where: key and file, particle index and
// position, time and step.
#include <stdexcept>
#include <string>

namespace mlsale {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  virtual int exit_code() const { return 1; }
};

// Bad case file, unknown key, wrong type, out-of-range value, inconsistent settings.
class ConfigError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 2; }
};

// Missing or unreadable file, unwritable output directory, malformed HDF5.
class IoError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 3; }
};

// Singular MLS moment matrix, too few neighbours for the basis, degenerate cloud.
class GeometryError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 4; }
};

// NaN/Inf, negative density or pressure, step-size collapse, solver failure during a run.
class NumericalError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return 5; }
};

}  // namespace mlsale
