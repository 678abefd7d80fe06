#pragma once
// Butcher table names of the two ARKODE steppers, validated here rather than by ARKODE (whose
// name lookup prints to stderr before failing), and the GKC21 pair that SUNDIALS 6.4 lacks.
#include <string>
#include <utility>

#include "time/integrator.hpp"
#include "time/sundials_holders.hpp"

namespace mlsale::stepping {

// IMEX families: ERK and DIRK halves must come from the same pair (same abscissae).
struct ImexPair {
  const char* stem;
  const char* erk;
  const char* dirk;
};

// The ERK table of method = explicit (settings.table, else settings.order). ConfigError when
// unknown.
std::string explicit_table(const IntegratorSettings& s);
// The ERK+DIRK pair of method = imex (settings.table, else settings.order). ConfigError when
// unknown.
ImexPair imex_tables(const IntegratorSettings& s);

// Whether the pair is GKC21, which ARKStep gets as tables (gkc21_tables), not by name.
bool is_gkc21(const ImexPair& p);
// GKC21's implicit and explicit tables, in ARKStepSetTables' order (ARKODE copies them).
std::pair<TablePtr, TablePtr> gkc21_tables();

}  // namespace mlsale::stepping
