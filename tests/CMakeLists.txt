add_executable(shearcell_tests
  test_main.cpp
  test_contact_law.cpp
  test_energy.cpp
  test_couette.cpp
  test_forces.cpp
  test_determinism.cpp
  test_bad_input.cpp
  test_resume.cpp
  test_watchdog.cpp
)
target_link_libraries(shearcell_tests PRIVATE shearcell_cli)
target_compile_definitions(shearcell_tests PRIVATE SHEARCELL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SHEARCELL_BINARY="$<TARGET_FILE:shearcell>")
add_dependencies(shearcell_tests shearcell)
include(${CMAKE_CURRENT_SOURCE_DIR}/catch_discover.cmake OPTIONAL)
add_test(NAME contact COMMAND shearcell_tests "[contact]")
add_test(NAME energy COMMAND shearcell_tests "[energy]")
add_test(NAME couette COMMAND shearcell_tests "[couette]")
add_test(NAME forces COMMAND shearcell_tests "[forces]")
add_test(NAME determinism COMMAND shearcell_tests "[determinism]")
add_test(NAME input COMMAND shearcell_tests "[input]")
add_test(NAME resume COMMAND shearcell_tests "[resume]")
add_test(NAME watchdog COMMAND shearcell_tests "[watchdog]")
add_test(NAME hdf5_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hdf5_readers.py
                 $<TARGET_FILE:shearcell> ${CMAKE_BINARY_DIR}/plugins
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/small_cell.toml)
