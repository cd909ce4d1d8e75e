add_library(shearcell_replay
  run_driver.cpp
  progress.cpp
  run_dir.cpp
  branch.cpp
  verify.cpp
  diff.cpp
  sweep.cpp
)
target_include_directories(shearcell_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearcell_replay PUBLIC shearcell_io)
add_dependencies(shearcell_replay build_commit)
