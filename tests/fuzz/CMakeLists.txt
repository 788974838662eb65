# libFuzzer targets (STRAY_FUZZ=ON, clang only): one executable per reader, each linked with
# -fsanitize=fuzzer (libFuzzer's main) on top of the address/undefined flags the whole tree is
# compiled with (see the top-level CMakeLists.txt). Run with scripts/ci_fuzz.sh.
set(fuzz_targets)
foreach(spec fuzz_toms_grid=stray_albedo fuzz_csv_grid=stray_albedo fuzz_catalog=stray_sensor
             fuzz_scenario=stray_study fuzz_lens_scatter=stray_raytrace fuzz_lens_file=stray_raytrace
             fuzz_checkpoint=stray_core)
  string(REPLACE "=" ";" parts ${spec})
  list(GET parts 0 target)
  list(GET parts 1 library)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE "${CMAKE_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE ${library})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  list(APPEND fuzz_targets ${target})
endforeach()
add_custom_target(stray_fuzz DEPENDS ${fuzz_targets})
