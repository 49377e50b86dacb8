find_package(benchmark REQUIRED)
# One program per file: benchmarks/bench_<name>.cpp -> bench_<name>.
file(GLOB grainpack_benchmarks CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS grainpack_benchmarks)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE grainpack::grainpack grainpack_dev_options benchmark::benchmark_main)
endforeach()
# The host shapes of the tests (a superball with a support function only) for the host rows.
target_include_directories(bench_narrowphase PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# FCL and Bullet side by side with collide(), on the same pairs as bench_narrowphase (needs
# libfcl-dev and libbullet-dev).
option(GRAINPACK_BENCH_PEERS "Build bench_narrowphase_peers (FCL and Bullet narrowphase)" OFF)
if(GRAINPACK_BENCH_PEERS)
  add_subdirectory(peers)
endif()
