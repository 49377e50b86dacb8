# A separate project that uses an installed grainpack, as a host code would.
cmake_minimum_required(VERSION 3.25)
project(grainpack_consumer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # the mix program steps a DEM: unoptimised it is 10x slower
endif()
find_package(grainpack REQUIRED)
add_executable(grainpack_consumer main.cpp)        # shapes, indices, a contact, a mesh
add_executable(grainpack_concrete_mix concrete_mix.cpp)  # the README's API tour
foreach(program IN ITEMS grainpack_consumer grainpack_concrete_mix)
  target_link_libraries(${program} PRIVATE grainpack::grainpack)
endforeach()
