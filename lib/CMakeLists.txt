# One library; one module per folder. New .cpp files in a module folder are picked up automatically.
file(GLOB MLSALE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(mlsale STATIC ${MLSALE_SOURCES})
target_include_directories(mlsale PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mlsale PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus
  PRIVATE mlsale_sundials mlsale_hdf5)
target_compile_definitions(mlsale PUBLIC MLSALE_VERSION="${PROJECT_VERSION}"
  MLSALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
