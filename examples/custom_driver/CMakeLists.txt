# A project of your own that uses an installed mlsale (docs/install.md):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<mlsale prefix> && cmake --build build
#   build/sine_flow --check          (exit code 0: the check passed)
cmake_minimum_required(VERSION 3.19)
# C as well as C++: CMake's FindHDF5, called by find_package(mlsale), inspects the C compiler.
project(custom_driver LANGUAGES C CXX)

find_package(mlsale 0.1 CONFIG REQUIRED)

add_executable(sine_flow sine_flow.cpp)
target_link_libraries(sine_flow PRIVATE mlsale::mlsale)
