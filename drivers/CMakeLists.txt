# One executable per test case: drivers/<case>.cpp -> <case>.
file(GLOB MLSALE_DRIVERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(MLSALE_DRIVER_TARGETS "")
foreach(src ${MLSALE_DRIVERS})
  get_filename_component(name ${src} NAME_WE)
  list(APPEND MLSALE_DRIVER_TARGETS ${name})
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mlsale)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
# The general flow driver parses the expressions of its case files with muParser.
target_link_libraries(flow PRIVATE PkgConfig::MUPARSER)
# Installed as <prefix>/bin/<case>; they find the case files in <prefix>/share/mlsale
# (core/data_dir.hpp).
install(TARGETS ${MLSALE_DRIVER_TARGETS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
