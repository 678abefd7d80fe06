#pragma once
// RAII holders of the SUNDIALS handles the steppers own (private to lib/time: only lib/time
// includes SUNDIALS headers). Destruction order is the owner's business: a stepper frees its
// ARKODE memory before the solvers and vectors attached to it, and the context last.
#include <arkode/arkode_butcher.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

#include <memory>
#include <type_traits>

#include "core/errors.hpp"

namespace mlsale::stepping {

struct ContextHolder {
  SUNContext ctx = nullptr;
  ContextHolder() {
    if (SUNContext_Create(nullptr, &ctx) != 0 || !ctx)
      throw NumericalError("SUNContext_Create failed");
  }
  ~ContextHolder() {
    if (ctx) SUNContext_Free(&ctx);
  }
  ContextHolder(const ContextHolder&) = delete;
  ContextHolder& operator=(const ContextHolder&) = delete;
};

struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct TableDeleter {
  void operator()(ARKodeButcherTable b) const { ARKodeButcherTable_Free(b); }
};
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using SolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter>;
using NonlinPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinDeleter>;
using TablePtr = std::unique_ptr<std::remove_pointer_t<ARKodeButcherTable>, TableDeleter>;

}  // namespace mlsale::stepping
