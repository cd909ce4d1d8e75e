add_executable(shearcell_tests
  test_main.cpp
  test_contact_law.cpp
  test_energy.cpp
  test_couette.cpp
  test_forces.cpp
  test_determinism.cpp
  test_bad_input.cpp
)
target_link_libraries(shearcell_tests PRIVATE shearcell_cli)
target_compile_definitions(shearcell_tests PRIVATE SHEARCELL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/catch_discover.cmake OPTIONAL)
add_test(NAME contact COMMAND shearcell_tests "[contact]")
add_test(NAME energy COMMAND shearcell_tests "[energy]")
add_test(NAME couette COMMAND shearcell_tests "[couette]")
add_test(NAME forces COMMAND shearcell_tests "[forces]")
add_test(NAME determinism COMMAND shearcell_tests "[determinism]")
add_test(NAME input COMMAND shearcell_tests "[input]")
