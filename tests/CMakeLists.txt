add_executable(shearcell_tests
  test_main.cpp
  test_contact_law.cpp
  test_energy.cpp
  test_couette.cpp
  test_forces.cpp
  test_neighbours.cpp
  test_threads.cpp
  test_paired.cpp
  test_determinism.cpp
  test_bad_input.cpp
  test_resume.cpp
  test_watchdog.cpp
  test_branch_replay.cpp
  test_analysis.cpp
  test_sweep.cpp
  test_schedules.cpp
  test_mechanics.cpp
  test_stress.cpp
  test_analyze_synthetic.cpp
  ${CMAKE_SOURCE_DIR}/io/fault_point_off.cpp
)
target_link_libraries(shearcell_tests PRIVATE shearcell_cli)
target_compile_definitions(shearcell_tests PRIVATE SHEARCELL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SHEARCELL_BINARY="$<TARGET_FILE:shearcell>"
                           SHEARCELL_FAULTS_BINARY="$<TARGET_FILE:shearcell_faults>")
add_dependencies(shearcell_tests shearcell shearcell_faults)
# The same command line whose write paths can pause at a named moment (SHEARCELL_FAULT=POINT:N),
# for the crash tests: never installed, never used for results.
add_executable(shearcell_faults ${CMAKE_SOURCE_DIR}/tools/commands/main.cpp faults/fault_point_pause.cpp)
target_link_libraries(shearcell_faults PRIVATE shearcell_cli)
set_target_properties(shearcell_faults PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# One ctest entry per Catch2 tag. `-w NoTests` makes an entry whose tag matches nothing
# fail (Catch2 2.13 exits 0 on an empty selection otherwise); `harness` checks that and
# that every test case is selected by some entry.
set(SHEARCELL_TEST_GROUPS contact energy couette forces schedules determinism input resume watchdog
                          branch replay analysis sweep mechanics stress)
foreach(group IN LISTS SHEARCELL_TEST_GROUPS)
  add_test(NAME ${group} COMMAND shearcell_tests "[${group}]" -w NoTests)
endforeach()
add_test(NAME harness COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_harness.sh
                              $<TARGET_FILE:shearcell_tests> ${SHEARCELL_TEST_GROUPS})
add_test(NAME hdf5_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hdf5_readers.py
                 $<TARGET_FILE:shearcell> ${CMAKE_BINARY_DIR}/plugins
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/small_cell.toml)
add_test(NAME vtk_export
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py
                 $<TARGET_FILE:shearcell> ${CMAKE_BINARY_DIR}/plugins
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/small_cell.toml)
# A real single-node Slurm cluster (its own munged, slurmctld, slurmd): about 1.5 min.
add_test(NAME slurm_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/test_slurm_sweep.sh
                 $<TARGET_FILE:shearcell> ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm_sweep PROPERTIES TIMEOUT 600)
# Every dataset, attribute and log line damaged in turn (quick mode: a third of them; the
# full run: /usr/bin/python3 tests/damage.py build/shearcell build/plugins tests/data/small_cell.toml).
# Every profile and mechanics figure drawn from a sheared run, the run at rest and a dense
# one, their axis limits checked (tests/check_plots.py, about 5 s).
add_test(NAME plots COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_plots.py
                            $<TARGET_FILE:shearcell> ${CMAKE_SOURCE_DIR})
set_tests_properties(plots PROPERTIES ENVIRONMENT "HDF5_PLUGIN_PATH=${CMAKE_BINARY_DIR}/plugins")
add_test(NAME damage
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/damage.py
                 $<TARGET_FILE:shearcell> ${CMAKE_BINARY_DIR}/plugins
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/small_cell.toml --quick)
# SIGKILLed at 20 seeded moments (half of them inside writes, paused there by
# shearcell_faults), resumed each time, compared with the uninterrupted run. The full run
# (100 kills): /usr/bin/python3 tools/kill_stress.py build/shearcell build/shearcell_faults \
#   build/plugins tests/data/small_cell.toml --replay
add_test(NAME kill_stress
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/kill_stress.py $<TARGET_FILE:shearcell>
                 $<TARGET_FILE:shearcell_faults> ${CMAKE_BINARY_DIR}/plugins
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/small_cell.toml --kills 20 --until 2.0 --seed 7)
# 100 seeded cases of mutated configs, particle files and event logs (tests/fuzz.py; the
# 1,000-case runs on the sanitizer build: tests/fuzz_sanitized.sh and tests/README.md).
add_test(NAME fuzz
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.py $<TARGET_FILE:shearcell>
                 ${CMAKE_SOURCE_DIR} --cases 100 --seed 11)
# Same bits from the other compiler (GCC/Clang) at -O3 and from -O0, with and without glibc's
# hwcaps tunables, as tests/data/reference_hashes.txt records (builds under build/same_bits/:
# about 3 min the first time).
add_test(NAME same_bits COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_same_bits.sh
                                ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(same_bits PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77)
# Which path glibc's libm takes, by its bits: same_bits checks the tunables switch it.
add_executable(libm_probe libm_probe.cpp)
target_compile_options(libm_probe PRIVATE ${SHEARCELL_FP_FLAGS})  # its own a*b + c as written too
add_test(NAME disk_full
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_disk_full.sh $<TARGET_FILE:shearcell>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/small_cell.toml)
set_tests_properties(disk_full PROPERTIES SKIP_RETURN_CODE 77)
# As root: disk_full and a Slurm batch job once more as the unprivileged `nobody`; as a plain
# user the suite itself is that check (then skipped, saying so).
add_test(NAME plain_user
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_plain_user.sh $<TARGET_FILE:shearcell>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(plain_user PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# The engine's flags keep a*b + c two roundings (core/fp_contract.hpp): skipped, and said
# so, on a processor without FMA.
add_subdirectory(aarch64)  # scene_hashes, natively too: the aarch64 entry holds it to `run`
add_executable(fp_probe fp_probe.cpp)
target_link_libraries(fp_probe PRIVATE shearcell_core)
add_test(NAME fp_contract COMMAND fp_probe)
set_tests_properties(fp_contract PROPERTIES SKIP_RETURN_CODE 77)
# Same bits on ARM64: the engine cross-compiled with g++-aarch64-linux-gnu and run under
# qemu-aarch64 gives tests/data/reference_hashes.txt (about 1 min the first time).
add_test(NAME aarch64_same_bits COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/aarch64/check_aarch64.sh
                                        ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(aarch64_same_bits PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
