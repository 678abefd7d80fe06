# Locate every third-party dependency once, as imported targets the rest of the build links.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
# nlohmann::json (header only, 3.9 for ordered_json) writes the summary line; only
# lib/io/json.cpp includes it (docs/design-notes.md).
find_package(nlohmann_json 3.9 REQUIRED)

# SUNDIALS' own CMake package lists static targets Debian does not ship, so find the pieces directly.
find_path(SUNDIALS_INCLUDE_DIR arkode/arkode_arkstep.h REQUIRED)
foreach(lib arkode nvecserial sunmatrixsparse sunlinsolklu sunlinsolspgmr sunnonlinsolnewton)
  find_library(SUNDIALS_${lib}_LIBRARY sundials_${lib} REQUIRED)
  list(APPEND SUNDIALS_LIBRARIES ${SUNDIALS_${lib}_LIBRARY})
endforeach()
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
find_library(COLAMD_LIBRARY colamd REQUIRED)
find_library(BTF_LIBRARY btf REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
# CHOLMOD factors the symmetric diffusion preconditioner of large clouds
# (lib/linalg/sparse_cholesky.cpp): a simplicial LL' factor (common.supernodal =
# CHOLMOD_SIMPLICIAL, measured faster than supernodal there) with CHOLMOD's default ordering
# (AMD; METIS nested dissection only where AMD fills badly).
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(mlsale_sundials INTERFACE)
target_include_directories(mlsale_sundials SYSTEM INTERFACE ${SUNDIALS_INCLUDE_DIR} ${KLU_INCLUDE_DIR})
target_link_libraries(mlsale_sundials INTERFACE ${SUNDIALS_LIBRARIES} ${KLU_LIBRARY} ${AMD_LIBRARY}
  ${COLAMD_LIBRARY} ${BTF_LIBRARY} ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

add_library(mlsale_hdf5 INTERFACE)
target_include_directories(mlsale_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(mlsale_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(mlsale_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})

find_package(Catch2 2 QUIET)
