# FindSuiteSparse: the SuiteSparse pieces mlsale uses (KLU with AMD, COLAMD and BTF under
# SUNDIALS' KLU solver; CHOLMOD for the symmetric diffusion preconditioner,
# lib/linalg/sparse_cholesky.cpp) as one imported target SuiteSparse::SuiteSparse. Debian's
# SuiteSparse 5 has no CMake package. Used by the build and by find_package(mlsale).
include(${CMAKE_CURRENT_LIST_DIR}/MlsaleFindPieces.cmake)
mlsale_find_pieces(SuiteSparse SuiteSparse::SuiteSparse HEADER klu.h SUFFIXES suitesparse
  LIBRARIES klu amd colamd btf cholmod suitesparseconfig)
