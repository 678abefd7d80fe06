# mlsale_find_pieces(<Package> <target> HEADER <file> [SUFFIXES <dir>...] LIBRARIES <name>...)
# For the find modules of libraries found by pieces (FindSUNDIALS.cmake, FindSuiteSparse.cmake):
# finds the header's folder (cache <Package>_INCLUDE_DIR) and each library (cache
# <Package>_<name>_LIBRARY), sets <Package>_FOUND and <Package>_LIBRARIES, and makes the
# imported target <target> that carries both. Installed beside mlsaleConfig.cmake.
include(FindPackageHandleStandardArgs)
function(mlsale_find_pieces package target)
  cmake_parse_arguments(F "" "HEADER" "SUFFIXES;LIBRARIES" ${ARGN})
  find_path(${package}_INCLUDE_DIR ${F_HEADER} PATH_SUFFIXES ${F_SUFFIXES})
  set(vars ${package}_INCLUDE_DIR)
  set(libs "")
  foreach(lib ${F_LIBRARIES})
    find_library(${package}_${lib}_LIBRARY ${lib})
    list(APPEND vars ${package}_${lib}_LIBRARY)
    list(APPEND libs ${${package}_${lib}_LIBRARY})
  endforeach()
  find_package_handle_standard_args(${package} REQUIRED_VARS ${vars})
  if(${package}_FOUND AND NOT TARGET ${target})
    add_library(${target} INTERFACE IMPORTED)
    set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
      "${${package}_INCLUDE_DIR}" INTERFACE_LINK_LIBRARIES "${libs}")
  endif()
  set(${package}_FOUND ${${package}_FOUND} PARENT_SCOPE)
  set(${package}_LIBRARIES ${libs} PARENT_SCOPE)
endfunction()
