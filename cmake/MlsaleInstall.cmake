# cmake --install <build> --prefix P (docs/install.md):
#   P/lib/libmlsale_<module>.a         the module libraries (lib/CMakeLists.txt)
#   P/include/mlsale/<module>/*.hpp    their headers: #include "semidiscrete/operator.hpp" with
#                                      -IP/include/mlsale, as inside this tree
#   P/bin/<case>                       the drivers (drivers/CMakeLists.txt)
#   P/share/mlsale/{cases,tools}       case files and reference tables, plotting tools; installed
#                                      drivers find them there (core/data_dir.hpp)
#   P/share/doc/mlsale/                the docs
#   P/lib/cmake/mlsale/                find_package(mlsale CONFIG): mlsale::mlsale (the whole
#                                      library) and mlsale::<module>
#   P/lib/pkgconfig/mlsale.pc          pkg-config --cflags --libs mlsale
include(CMakePackageConfigHelpers)
set(MLSALE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mlsale)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mlsale/cases)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mlsale/tools
  USE_SOURCE_PERMISSIONS PATTERN "__pycache__" EXCLUDE PATTERN "*.egg-info" EXCLUDE
  PATTERN "build" EXCLUDE)  # the mlsale_tools package and pyproject.toml too (docs/tools.md)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(EXPORT mlsaleTargets NAMESPACE mlsale:: DESTINATION ${MLSALE_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/mlsaleConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mlsaleConfig.cmake INSTALL_DESTINATION ${MLSALE_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a minor version may break the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mlsaleConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mlsaleConfig.cmake ${PROJECT_BINARY_DIR}/mlsaleConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/FindSUNDIALS.cmake ${CMAKE_CURRENT_LIST_DIR}/FindSuiteSparse.cmake
  ${CMAKE_CURRENT_LIST_DIR}/MlsaleFindPieces.cmake
  DESTINATION ${MLSALE_CMAKE_DIR})

# mlsale.pc. The libraries are static, so Libs lists every module (top to bottom, the order a
# static link needs) and every dependency, with the paths this build found (Debian's hdf5.pc
# names the MPI flavour, not the serial HDF5 the build uses).
set(pc_libs "")
set(modules ${MLSALE_MODULES})
list(REVERSE modules)
foreach(m ${modules})
  get_target_property(type mlsale_${m} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    string(APPEND pc_libs " -lmlsale_${m}")
  endif()
endforeach()
set(toml_lib "")
get_target_property(type tomlplusplus::tomlplusplus TYPE)
if(NOT type STREQUAL "INTERFACE_LIBRARY")
  get_target_property(toml_lib tomlplusplus::tomlplusplus LOCATION)
endif()
set(mpi_libs "")
if(MLSALE_MPI)
  set(mpi_libs ${MLSALE_NVECPARALLEL_LIBRARY} ${MPI_C_LIBRARIES})
endif()
foreach(lib ${toml_lib} ${HDF5_C_LIBRARIES} ${SUNDIALS_LIBRARIES} ${SuiteSparse_LIBRARIES} ${mpi_libs})
  string(APPEND pc_libs " ${lib}")
endforeach()
set(pc_cflags "")
get_target_property(eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
foreach(dir ${eigen_dirs})
  string(APPEND pc_cflags " -I${dir}")
endforeach()
string(APPEND pc_cflags " ${OpenMP_CXX_FLAGS}")
string(APPEND pc_libs " ${OpenMP_CXX_FLAGS}")
file(RELATIVE_PATH pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)  # relocatable: via ${pcfiledir}
string(REGEX REPLACE "/$" "" pc_to_prefix "${pc_to_prefix}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/mlsale.pc.in ${PROJECT_BINARY_DIR}/mlsale.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/mlsale.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
