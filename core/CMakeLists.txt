add_library(shearcell_core
  collision_probe.cpp
  cpu_features.cpp
  elementary.cpp
  couette_scene.cpp
  energy_probe.cpp
  forces.cpp
  fp_contract.cpp
  histogram.cpp
  disk_order.cpp
  neighbour_list.cpp
  sweep_plan.cpp
  separation_growth.cpp
  shear_band.cpp
  particles_scene.cpp
  perturb.cpp
  phase_plan.cpp
  profile_stats.cpp
  ring_profiles.cpp
  simulation.cpp
  simulation_serial.cpp
  simulation_fast.cpp
  simulation_paired.cpp
  stage_timing.cpp
  step_plan.cpp
  state_hash.cpp
  walls.cpp
  watchdog.cpp
)
# The x86-64 kernel sets (AVX2, AVX-512), each file compiled for its instruction set in a
# region of its own (lanes/target.hpp); elsewhere the engine runs the law at width 1.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(shearcell_core PRIVATE kick_avx.cpp kick_avx512.cpp pair_pass_avx.cpp
                                        pair_pass_avx512.cpp)
endif()
add_dependencies(shearcell_core build_commit)
# SPEC.md §3's arithmetic, for the engine and everything compiled against it.
target_compile_options(shearcell_core PUBLIC ${SHEARCELL_FP_FLAGS})
target_include_directories(shearcell_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(shearcell_core PUBLIC OpenMP::OpenMP_CXX PRIVATE PkgConfig::XXHASH)
