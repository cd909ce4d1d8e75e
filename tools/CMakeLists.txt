# tools/: the command line (commands/), the plot scripts it runs (plots/), the benchmarks
# (bench/) and the figures the manual shows (figures/).
add_library(shearcell_cli
  commands/accuracy.cpp
  commands/analyze.cpp
  commands/analyze_mechanics.cpp
  commands/bench.cpp
  commands/bench_tune.cpp
  commands/cli.cpp
  commands/export_vtk.cpp
  commands/plot_script.cpp
  commands/stress.cpp
  commands/sweep_cmd.cpp
)
target_include_directories(shearcell_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/commands)
target_link_libraries(shearcell_cli PUBLIC shearcell_replay)

# io/'s fault points do nothing in the shipped binary (tests/faults/ builds one that pauses).
add_executable(shearcell commands/main.cpp ${CMAKE_SOURCE_DIR}/io/fault_point_off.cpp)
target_link_libraries(shearcell PRIVATE shearcell_cli)
set_target_properties(shearcell PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(shearcell_cli PRIVATE SHEARCELL_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                           SHEARCELL_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
                           SHEARCELL_BINARY_DEFAULT="${CMAKE_BINARY_DIR}/shearcell")
add_dependencies(shearcell_cli build_commit)

# A benchmark, not a command: the cost per particle-step of several run directories'
# states, interleaved in one process (tools/bench/per_particle/per_particle.cpp).
add_executable(per_particle bench/per_particle/per_particle.cpp ${CMAKE_SOURCE_DIR}/io/fault_point_off.cpp)
target_link_libraries(per_particle PRIVATE shearcell_cli)
set_target_properties(per_particle PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
