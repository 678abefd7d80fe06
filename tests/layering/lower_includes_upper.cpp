// Must NOT compile: linalg sits below time (design.md §2), so time's headers are not visible to a
// target that links only mlsale_linalg. The CTest test layering_enforced expects this failure.
#include "linalg/sparse_lu.hpp"
#include "time/integrator.hpp"
