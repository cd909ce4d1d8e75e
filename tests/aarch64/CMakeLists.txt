# The scene-hash driver: the engine, the config reader and the scene builder, with no HDF5,
# zstd or CLI, so that it builds for any architecture the engine does.
set(io ${CMAKE_SOURCE_DIR}/io)
add_executable(scene_hashes scene_hashes.cpp ${io}/config.cpp ${io}/engine_tuning.cpp ${io}/scene_setup.cpp
                            ${io}/particles_csv.cpp ${io}/json.cpp)
target_include_directories(scene_hashes PRIVATE ${io})
target_link_libraries(scene_hashes PRIVATE shearcell_core tomlplusplus::tomlplusplus)
set_target_properties(scene_hashes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(SHEARCELL_ENGINE_ONLY)
  add_executable(fp_probe ${CMAKE_SOURCE_DIR}/tests/fp_probe.cpp)
  target_link_libraries(fp_probe PRIVATE shearcell_core)
  set_target_properties(fp_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
