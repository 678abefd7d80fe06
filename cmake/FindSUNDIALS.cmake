# FindSUNDIALS: the pieces of SUNDIALS mlsale uses (ARKODE, serial N_Vector, sparse matrix, KLU
# and SPGMR linear solvers, Newton nonlinear solver) as one imported target SUNDIALS::SUNDIALS.
# SUNDIALS' own CMake package lists static targets Debian does not ship, so the pieces are found
# directly. Used by the build (cmake/MlsaleDependencies.cmake) and, installed next to
# mlsaleConfig.cmake, by find_package(mlsale) (find_dependency(SUNDIALS MODULE)).
include(${CMAKE_CURRENT_LIST_DIR}/MlsaleFindPieces.cmake)
mlsale_find_pieces(SUNDIALS SUNDIALS::SUNDIALS HEADER arkode/arkode_arkstep.h
  LIBRARIES sundials_arkode sundials_nvecserial sundials_sunmatrixsparse sundials_sunlinsolklu
  sundials_sunlinsolspgmr sundials_sunnonlinsolnewton)
