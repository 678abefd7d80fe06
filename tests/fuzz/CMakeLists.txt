# libFuzzer targets (MLSALE_FUZZ=ON, clang only). Each links just the sources it exercises, so
# a fuzz build compiles a handful of files, not the library:
#   fuzz_params   Params::load_file on the input (a TOML case file) with a driver's registry,
#                 then the to_toml round trip and one --set override (the input's last line)
#   fuzz_restart  SnapshotReader and read_restart<2> on the input written to an .h5 file
# Run: fuzz_<target> -max_total_time=30 tests/fuzz/corpus/<target>  (what .ci/run does).
set(MLSALE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -O1)
set(lib ${PROJECT_SOURCE_DIR}/lib)
function(mlsale_fuzz_target name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${lib} ${PROJECT_BINARY_DIR}/generated_include)
  target_compile_options(${name} PRIVATE ${MLSALE_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

mlsale_fuzz_target(fuzz_params ${lib}/params/params.cpp)
target_link_libraries(fuzz_params PRIVATE tomlplusplus::tomlplusplus)

mlsale_fuzz_target(fuzz_restart ${lib}/driver/restart_file.cpp ${lib}/io/snapshot.cpp
  ${lib}/io/h5file.cpp)
target_link_libraries(fuzz_restart PRIVATE mlsale_hdf5 Eigen3::Eigen)
