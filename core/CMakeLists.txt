add_library(shearcell_core
  collision_probe.cpp
  cpu_features.cpp
  elementary.cpp
  couette_scene.cpp
  energy_probe.cpp
  forces.cpp
  histogram.cpp
  disk_order.cpp
  neighbour_list.cpp
  sweep_plan.cpp
  kick_avx.cpp
  kick_avx512.cpp
  pair_pass_avx.cpp
  pair_pass_avx512.cpp
  separation_growth.cpp
  shear_band.cpp
  particles_scene.cpp
  perturb.cpp
  phase_plan.cpp
  profile_stats.cpp
  ring_profiles.cpp
  simulation.cpp
  simulation_serial.cpp
  simulation_paired.cpp
  stage_timing.cpp
  state_hash.cpp
  walls.cpp
  watchdog.cpp
)
add_dependencies(shearcell_core build_commit)
target_include_directories(shearcell_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(shearcell_core PUBLIC OpenMP::OpenMP_CXX PRIVATE PkgConfig::XXHASH)
