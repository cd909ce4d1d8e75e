add_library(shearcell_io
  config.cpp
  event_log.cpp
  json.cpp
  particles_csv.cpp
  scene_setup.cpp
)
target_include_directories(shearcell_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearcell_io PUBLIC shearcell_core PRIVATE tomlplusplus::tomlplusplus PkgConfig::XXHASH)
