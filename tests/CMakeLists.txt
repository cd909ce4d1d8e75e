add_executable(shearcell_tests
  test_main.cpp
  test_contact_law.cpp
)
target_link_libraries(shearcell_tests PRIVATE shearcell_cli)
target_compile_definitions(shearcell_tests PRIVATE SHEARCELL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(${CMAKE_CURRENT_SOURCE_DIR}/catch_discover.cmake OPTIONAL)
add_test(NAME contact COMMAND shearcell_tests "[contact]")
