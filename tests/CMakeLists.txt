# Each tests/test_<name>.cpp becomes one Catch2 executable and one CTest test labelled "unit".
# Tests labelled "long" (tests/long.cmake) are validation runs CI does not execute.
add_library(mlsale_catch_main OBJECT catch_main.cpp)
if(TARGET Catch2::Catch2)
  target_link_libraries(mlsale_catch_main PUBLIC Catch2::Catch2)
endif()
file(GLOB MLSALE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${MLSALE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:mlsale_catch_main>)
  target_link_libraries(${name} PRIVATE mlsale mlsale_hdf5)
  if(TARGET Catch2::Catch2)
    target_link_libraries(${name} PRIVATE Catch2::Catch2)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS unit
    ENVIRONMENT "MLSALE_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp;OMP_NUM_THREADS=2;OMP_WAIT_POLICY=PASSIVE")
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regression.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/regression.cmake)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/long.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/long.cmake)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/tools.cmake)  # the Python tools (label tools)

# The layering is enforced by the build (lib/CMakeLists.txt): a target that links a module sees
# the headers of that module and of those below it, and no others. The probes are built only by
# these tests: the control must compile, and the probe that includes an upper module's header
# must fail on exactly that include.
add_library(layering_control OBJECT EXCLUDE_FROM_ALL layering/lower_includes_lower.cpp)
target_link_libraries(layering_control PRIVATE mlsale_linalg)
add_library(layering_probe OBJECT EXCLUDE_FROM_ALL layering/lower_includes_upper.cpp)
target_link_libraries(layering_probe PRIVATE mlsale_linalg)
add_test(NAME layering_control COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}
  --target layering_control)
add_test(NAME layering_enforced COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}
  --target layering_probe)
set_tests_properties(layering_control PROPERTIES LABELS unit RESOURCE_LOCK layering_build)
set_tests_properties(layering_enforced PROPERTIES LABELS unit RESOURCE_LOCK layering_build
  PASS_REGULAR_EXPRESSION "time/integrator.hpp: No such file")
# docs/modules.dot (drawn in docs/architecture.md) is the module graph of this build.
add_test(NAME module_graph COMMAND ${CMAKE_COMMAND} -E compare_files
  ${PROJECT_BINARY_DIR}/modules.dot ${PROJECT_SOURCE_DIR}/docs/modules.dot)
set_tests_properties(module_graph PROPERTIES LABELS unit)

# The install test (tests/install/install_test.sh, docs/install.md): cmake --install into a
# fresh prefix, then examples/custom_driver built against it with find_package(mlsale) and with
# pkg-config alone. Needs the drivers and libraries built (it installs this build tree); not at
# the same time as the layering tests, whose cmake --build may regenerate the install scripts.
add_test(NAME install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_test)
set_tests_properties(install PROPERTIES LABELS install TIMEOUT 300 RESOURCE_LOCK layering_build
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
