# A project of a granmod user: find_package(granmod) from an installed prefix, link the library.
cmake_minimum_required(VERSION 3.22)
project(granmod_consumer LANGUAGES CXX)
find_package(granmod 0.1 REQUIRED)
add_executable(lattice_moduli main.cpp)
target_link_libraries(lattice_moduli PRIVATE granmod::granmod)
