# Other libraries' narrowphase next to grainpack's (GRAINPACK_BENCH_PEERS=ON): FCL and Bullet,
# as Debian packages. Bullet in double precision: Debian ships it as the -float64 libraries,
# found through bullet-float64.pc (BulletConfig.cmake describes the single-precision build).
find_package(fcl CONFIG QUIET)
if(NOT fcl_FOUND)
  message(FATAL_ERROR "GRAINPACK_BENCH_PEERS needs FCL 0.7: install the Debian package libfcl-dev")
endif()
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(grainpack_bullet QUIET IMPORTED_TARGET bullet-float64)
endif()
if(NOT grainpack_bullet_FOUND)
  message(FATAL_ERROR "GRAINPACK_BENCH_PEERS needs Bullet in double precision (bullet-float64.pc) "
                      "and pkg-config: install the Debian packages libbullet-dev and pkg-config")
endif()

add_executable(bench_narrowphase_peers bench_narrowphase_peers.cpp)
target_link_libraries(bench_narrowphase_peers PRIVATE
  grainpack::grainpack grainpack_dev_options benchmark::benchmark_main fcl PkgConfig::grainpack_bullet)
