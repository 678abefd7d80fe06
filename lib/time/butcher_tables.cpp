#include "time/butcher_tables.hpp"

#include <cmath>
#include <cstring>

#include "core/errors.hpp"

namespace mlsale::stepping {
namespace {

const char* const kErkNames[] = {
    "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
    "ARKODE_ZONNEVELD_5_3_4",      "ARKODE_ARK436L2SA_ERK_6_3_4",   "ARKODE_SAYFY_ABURUB_6_3_4",
    "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",         "ARKODE_DORMAND_PRINCE_7_4_5",
    "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",           "ARKODE_FEHLBERG_13_7_8",
    "ARKODE_KNOTH_WOLKE_3_3",      "ARKODE_ARK437L2SA_ERK_7_3_4",   "ARKODE_ARK548L2SAb_ERK_8_4_5"};

// GKC21 is built here (gkc21_tables); the others are ARKODE's own.
constexpr const char* kGkc21Dirk = "GKC21_DIRK_3_1_2";
const ImexPair kImexPairs[] = {
    {"GKC21", "GKC21_ERK_3_1_2", kGkc21Dirk},
    {"ARKODE_ARK324L2SA", "ARKODE_ARK324L2SA_ERK_4_2_3", "ARKODE_ARK324L2SA_DIRK_4_2_3"},
    {"ARKODE_ARK436L2SA", "ARKODE_ARK436L2SA_ERK_6_3_4", "ARKODE_ARK436L2SA_DIRK_6_3_4"},
    {"ARKODE_ARK437L2SA", "ARKODE_ARK437L2SA_ERK_7_3_4", "ARKODE_ARK437L2SA_DIRK_7_3_4"},
    {"ARKODE_ARK548L2SA", "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_ARK548L2SA_DIRK_8_4_5"},
    {"ARKODE_ARK548L2SAb", "ARKODE_ARK548L2SAb_ERK_8_4_5", "ARKODE_ARK548L2SAb_DIRK_8_4_5"}};

}  // namespace

std::string explicit_table(const IntegratorSettings& s) {
  if (!s.table.empty()) {
    for (const char* n : kErkNames)
      if (s.table == n) return s.table;
    std::string known;
    for (const char* n : kErkNames) known += std::string(known.empty() ? "" : ", ") + n;
    throw ConfigError("integrator.table: unknown explicit ARKODE table '" + s.table +
                      "' (known: " + known + ")");
  }
  switch (s.effective_order()) {
    case 2:
      return "ARKODE_HEUN_EULER_2_1_2";
    case 3:
      return "ARKODE_BOGACKI_SHAMPINE_4_2_3";
    case 4:
      return "ARKODE_ZONNEVELD_5_3_4";
    case 5:
      return "ARKODE_DORMAND_PRINCE_7_4_5";
    default:
      throw ConfigError("integrator.order = " + std::to_string(s.order) +
                        " is not available for method = explicit (use 2, 3, 4 or 5)");
  }
}

ImexPair imex_tables(const IntegratorSettings& s) {
  if (!s.table.empty()) {
    for (const ImexPair& p : kImexPairs) {
      if (s.table == p.stem || s.table == std::string(p.erk) + "+" + p.dirk) return p;
    }
    std::string known;
    for (const ImexPair& p : kImexPairs)
      known +=
          std::string(known.empty() ? "" : ", ") + p.stem + " (= " + p.erk + "+" + p.dirk + ")";
    throw ConfigError("integrator.table: unknown IMEX ARKODE table pair '" + s.table +
                      "' (known: " + known + ")");
  }
  switch (s.effective_order()) {
    case 2:
      return kImexPairs[0];
    case 3:
      return kImexPairs[1];
    case 4:
      return kImexPairs[2];
    case 5:
      return kImexPairs[4];
    default:
      throw ConfigError("integrator.order = " + std::to_string(s.order) +
                        " is not available for method = imex (use 2, 3, 4 or 5)");
  }
}

bool is_gkc21(const ImexPair& p) { return std::strcmp(p.dirk, kGkc21Dirk) == 0; }

// The second-order IMEX pair of Giraldo, Kelly & Constantinescu (2013, SIAM J. Sci. Comput. 35,
// B1162), "ARK2": three stages, the first explicit, the DIRK half an L-stable ESDIRK, so two
// implicit solves a step against ARK324's three; first-order embedding. SUNDIALS has it from
// 6.6 on (ARKODE_ARK2_*, later GKC21); 6.4 does not, so the tables are built here. With
// g = 1 - 1/sqrt2, d = 1/(2 sqrt2), a = (3 + 2 sqrt2)/6, e = (4 - sqrt2)/8, c = (0, 2g, 1):
//   ERK:  A21 = 2g, A31 = 1 - a, A32 = a;      DIRK: A21 = A22 = g, A31 = A32 = d, A33 = g;
//   both: b = (d, d, g), embedding (e, e, d).
std::pair<TablePtr, TablePtr> gkc21_tables() {
  const realtype r2 = std::sqrt(2.0), g = 1 - 1 / r2, d = 1 / (2 * r2), a = (3 + 2 * r2) / 6,
                 e = (4 - r2) / 8;
  realtype c[3] = {0, 2 * g, 1}, b[3] = {d, d, g}, emb[3] = {e, e, d};
  realtype Ae[9] = {0, 0, 0, 2 * g, 0, 0, 1 - a, a, 0};
  realtype Ai[9] = {0, 0, 0, g, g, 0, d, d, g};
  TablePtr bi(ARKodeButcherTable_Create(3, 2, 1, c, Ai, b, emb));
  TablePtr be(ARKodeButcherTable_Create(3, 2, 1, c, Ae, b, emb));
  if (!bi || !be) throw NumericalError("ARKodeButcherTable_Create failed");
  return {std::move(bi), std::move(be)};
}

}  // namespace mlsale::stepping
