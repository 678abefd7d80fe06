// Must compile: the positive control of layering_enforced (a module sees itself and what it
// links).
#include "core/types.hpp"
#include "linalg/sparse_lu.hpp"
