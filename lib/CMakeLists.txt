# One CMake target per module (one folder of lib/), bottom to top as in design.md §2. Each module
# links only the modules below it, and its headers are visible only to the targets that link it:
# module m's include root holds nothing but a link m -> lib/m, so an #include "upper/x.hpp" from
# a lower module fails to compile (tests/layering/ checks that it does). New .cpp files in a
# module folder are picked up automatically. The graph of these targets is written to
# ${PROJECT_BINARY_DIR}/modules.dot at configure time; docs/architecture.md shows it, and the
# CTest test `module_graph` fails when the committed copy (docs/modules.dot) is out of date.
# Installed (docs/install.md), module m is mlsale::m, its headers are in
# <prefix>/include/mlsale/m/ and every module sees <prefix>/include/mlsale, so the same
# #include "m/x.hpp" lines work (the layering is checked in this build, not in a user's).
set(MLSALE_MODULE_EDGES "" CACHE INTERNAL "")
set(MLSALE_MODULES "" CACHE INTERNAL "")

# mlsale_module(NAME [DEPS module...] [PUBLIC_LIBS target...] [PRIVATE_LIBS target...])
function(mlsale_module name)
  cmake_parse_arguments(M "" "" "DEPS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/module_include/${name})
  file(MAKE_DIRECTORY ${root})
  if(NOT EXISTS ${root}/${name})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${name} ${root}/${name} SYMBOLIC)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  set(deps ${M_DEPS})
  list(TRANSFORM deps PREPEND mlsale_)
  if(sources)
    add_library(mlsale_${name} STATIC ${sources})
    target_include_directories(mlsale_${name} PUBLIC $<BUILD_INTERFACE:${root}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mlsale>)
    target_link_libraries(mlsale_${name} PUBLIC ${deps} ${M_PUBLIC_LIBS} PRIVATE ${M_PRIVATE_LIBS})
  else()  # header-only
    add_library(mlsale_${name} INTERFACE)
    target_include_directories(mlsale_${name} INTERFACE $<BUILD_INTERFACE:${root}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mlsale>)
    target_link_libraries(mlsale_${name} INTERFACE ${deps} ${M_PUBLIC_LIBS})
  endif()
  set_target_properties(mlsale_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS mlsale_${name} EXPORT mlsaleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${name}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mlsale/${name} FILES_MATCHING PATTERN "*.hpp")
  set(MLSALE_MODULES "${MLSALE_MODULES};${name}" CACHE INTERNAL "")
  set(edges ${MLSALE_MODULE_EDGES})
  foreach(d ${M_DEPS})
    list(APPEND edges "${name} -> ${d}")
  endforeach()
  if(NOT M_DEPS)
    list(APPEND edges "${name}")
  endif()
  set(MLSALE_MODULE_EDGES "${edges}" CACHE INTERNAL "")
endfunction()

# Every module compiles with the same flags and definitions (they come through core), so moving
# code between modules never changes the generated code.
mlsale_module(core PUBLIC_LIBS Eigen3::Eigen OpenMP::OpenMP_CXX)
# core/version.hpp (MLSALE_VERSION) is generated, in an include root of its own beside core's.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
  ${PROJECT_BINARY_DIR}/generated_include/core/version.hpp @ONLY)
target_include_directories(mlsale_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated_include>)
install(FILES ${PROJECT_BINARY_DIR}/generated_include/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mlsale/core)
# Where data_dir() (core/data_dir.hpp) looks for cases/ and tools/: beside an installed program
# first, the source tree (build-tree programs) last. Only core/data_dir.cpp sees these.
file(RELATIVE_PATH MLSALE_BIN_TO_DATA /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/mlsale)
set_property(SOURCE core/data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  MLSALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MLSALE_BIN_TO_DATA="${MLSALE_BIN_TO_DATA}")
mlsale_module(params DEPS core PRIVATE_LIBS tomlplusplus::tomlplusplus)
mlsale_module(particles DEPS core)
mlsale_module(neighbors DEPS particles)
mlsale_module(approx DEPS neighbors)
mlsale_module(physics DEPS core)
mlsale_module(riemann DEPS physics)
mlsale_module(scheme DEPS params approx riemann)
mlsale_module(linalg DEPS core PRIVATE_LIBS SUNDIALS::SUNDIALS SuiteSparse::SuiteSparse)
# The contract between a semi-discretisation and a time integrator (f_E, f_I, Jacobian,
# preconditioner): below both, so that neither knows the other.
mlsale_module(ode DEPS linalg)
mlsale_module(semidiscrete DEPS scheme ode)
# MLSALE_MPI (cmake/MlsaleDependencies.cmake): only the two modules that include mpi.h see MPI
# and the definition, privately (lib/time for NVECTOR_PARALLEL, lib/parallel); every other
# module compiles exactly as in a build without MPI.
set(MLSALE_TIME_MPI_LIBS "")
if(MLSALE_MPI)
  set(MLSALE_TIME_MPI_LIBS ${MLSALE_NVECPARALLEL_LIBRARY} MPI::MPI_C)
endif()
mlsale_module(time DEPS ode params PRIVATE_LIBS SUNDIALS::SUNDIALS SuiteSparse::SuiteSparse
  ${MLSALE_TIME_MPI_LIBS})
mlsale_module(analysis DEPS approx physics)
mlsale_module(io DEPS core PRIVATE_LIBS hdf5::hdf5 nlohmann_json::nlohmann_json)
mlsale_module(observers DEPS semidiscrete time io)
# MPI domain decomposition (issue 21): partition, halos, the operator on owned particles.
mlsale_module(parallel DEPS semidiscrete)
if(MLSALE_MPI)
  target_link_libraries(mlsale_parallel PRIVATE MPI::MPI_C)
  # The C API only: OpenMPI's and MPICH's mpi.h otherwise pull in the deprecated C++ bindings.
  target_compile_definitions(mlsale_parallel PRIVATE MLSALE_MPI=1 OMPI_SKIP_MPICXX=1
    MPICH_SKIP_MPICXX=1)
  target_compile_definitions(mlsale_time PRIVATE MLSALE_MPI=1 OMPI_SKIP_MPICXX=1
    MPICH_SKIP_MPICXX=1)
endif()
mlsale_module(driver DEPS observers analysis parallel)

# What drivers, tests and benchmarks link: the whole library.
add_library(mlsale INTERFACE)
target_link_libraries(mlsale INTERFACE mlsale_driver)
install(TARGETS mlsale EXPORT mlsaleTargets)

string(JOIN ";\n  " edges ${MLSALE_MODULE_EDGES})
file(WRITE ${PROJECT_BINARY_DIR}/modules.dot
  "// Generated by lib/CMakeLists.txt: module -> module it links (design.md §2).\n"
  "digraph mlsale_modules {\n  rankdir = BT;\n  node [shape = box, fontname = \"Helvetica\"];\n"
  "  ${edges};\n}\n")
