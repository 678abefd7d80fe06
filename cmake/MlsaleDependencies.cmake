# Locate every third-party dependency once, as imported targets the rest of the build links.
# The installed package finds the same ones again (cmake/mlsaleConfig.cmake.in): the module
# libraries are static, so their consumers link these too.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
# nlohmann::json (header only, 3.9 for ordered_json) writes the summary line; only
# lib/io/json.cpp includes it (docs/design-notes.md).
find_package(nlohmann_json 3.9 REQUIRED)
# SUNDIALS and SuiteSparse by pieces (cmake/FindSUNDIALS.cmake, cmake/FindSuiteSparse.cmake).
# CHOLMOD factors the symmetric diffusion preconditioner of large clouds
# (lib/linalg/sparse_cholesky.cpp): a simplicial LL' factor (common.supernodal =
# CHOLMOD_SIMPLICIAL, measured faster than supernodal there) with CHOLMOD's default ordering
# (AMD; METIS nested dissection only where AMD fills badly).
find_package(SUNDIALS MODULE REQUIRED)
find_package(SuiteSparse MODULE REQUIRED)

# muParser: the expressions of the general flow driver's case files (drivers/flow.cpp only).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

# MPI (issue 21, docs/scaling.md): ON where an MPI implementation is found. With it the drivers
# run on several ranks under mpirun (lib/parallel, NVECTOR_PARALLEL); OFF builds the serial
# library exactly as without MPI (lib/parallel then holds its one-rank stand-ins).
find_package(MPI QUIET COMPONENTS C)
option(MLSALE_MPI "Build with MPI (domain decomposition, NVECTOR_PARALLEL)" ${MPI_C_FOUND})
if(MLSALE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  find_library(MLSALE_NVECPARALLEL_LIBRARY sundials_nvecparallel REQUIRED)
  find_program(MLSALE_MPIEXEC NAMES mpirun mpiexec REQUIRED)
endif()

# The names the tests and fuzz targets link.
add_library(mlsale_hdf5 ALIAS hdf5::hdf5)

find_package(Catch2 2 QUIET)
