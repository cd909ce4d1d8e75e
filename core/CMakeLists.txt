# The engine and the pure estimators, a library per concern so that the dependencies point
# one way (core/README.md, "The parts"):
#   model ← law ← engine ← scene ← probes;  law ← mechanics ← scene;
#   analysis (pure estimators) on its own.
# shearcell_core is all of them, for io/ and everything above it.

# State, model, walls, elementary functions, rng, state hash: what every part reads. The
# determinism contract (SPEC.md §3) is its PUBLIC property, so every part and everything
# compiled against the engine gets it.
add_library(shearcell_model
  model/elementary.cpp
  model/fp_contract.cpp
  model/state_hash.cpp
  model/walls.cpp
)
target_compile_options(shearcell_model PUBLIC ${SHEARCELL_FP_FLAGS})
target_include_directories(shearcell_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/model
                                                  ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(shearcell_model PRIVATE PkgConfig::XXHASH)
add_dependencies(shearcell_model build_commit)

# The contact law, the bottom friction, the kick and the drift, written once over a lane
# type (law/lanes/law.inl): headers only.
add_library(shearcell_law INTERFACE)
target_include_directories(shearcell_law INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/law)
target_link_libraries(shearcell_law INTERFACE shearcell_model)

# The Simulation and its step: the plan, the neighbour list, the sum table, the sweep, the
# kernels, the reference step and Gear.
add_library(shearcell_engine
  engine/cpu_features.cpp
  engine/disk_order.cpp
  engine/forces.cpp
  engine/neighbour_list.cpp
  engine/pair_split.cpp
  engine/simulation.cpp
  engine/simulation_fast.cpp
  engine/simulation_paired.cpp
  engine/simulation_serial.cpp
  engine/stage_timing.cpp
  engine/step_plan.cpp
  engine/sweep_plan.cpp
  engine/watchdog.cpp
)
# The x86-64 kernel sets (AVX2, AVX-512), each file compiled for its instruction set in a
# region of its own (law/lanes/target.hpp); elsewhere the engine runs the law at width 1.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(shearcell_engine PRIVATE engine/kernels/kick_avx.cpp engine/kernels/kick_avx512.cpp
                                          engine/kernels/pair_pass_avx.cpp
                                          engine/kernels/pair_pass_avx512.cpp)
endif()
target_include_directories(shearcell_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_link_libraries(shearcell_engine PUBLIC shearcell_law OpenMP::OpenMP_CXX)

# The contacts of a state apart from the step, what the walls and the bottom receive, and
# the stress across the gap: pure functions of a state or a frame.
add_library(shearcell_mechanics
  mechanics/contact_stress.cpp
  mechanics/contacts.cpp
  mechanics/wall_reactions.cpp
)
target_include_directories(shearcell_mechanics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/mechanics)
target_link_libraries(shearcell_mechanics PUBLIC shearcell_law)

# Scenes and their protocol: the Couette cell, a particles file, the phases, perturbations.
add_library(shearcell_scene
  scene/couette_scene.cpp
  scene/particles_scene.cpp
  scene/perturb.cpp
  scene/phase_plan.cpp
  scene/wheel_drive.cpp
)
target_include_directories(shearcell_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scene)
target_link_libraries(shearcell_scene PUBLIC shearcell_engine shearcell_mechanics)

# Probes of the physics: binary collisions, the energy of an undamped gas.
add_library(shearcell_probes probes/collision_probe.cpp probes/energy_probe.cpp)
target_include_directories(shearcell_probes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/probes)
target_link_libraries(shearcell_probes PUBLIC shearcell_scene)

# The paper's estimators over plain arrays: profiles, block statistics, the shear band,
# histograms, the growth of a separation.
add_library(shearcell_analysis
  analysis/histogram.cpp
  analysis/profile_stats.cpp
  analysis/ring_profiles.cpp
  analysis/separation_growth.cpp
  analysis/shear_band.cpp
)
target_include_directories(shearcell_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/analysis)
target_link_libraries(shearcell_analysis PUBLIC shearcell_model)

add_library(shearcell_core INTERFACE)
target_link_libraries(shearcell_core INTERFACE shearcell_probes shearcell_analysis)
