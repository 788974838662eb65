# One gtest executable per folder under test (stray_tests_<folder>), so that a module being
# written in one folder never stops another folder's tests from building. `stray_tests` builds all.
find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

set(all_tests)
foreach(folder core geometry optics raytrace albedo sensor plot study app cli)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp")
  if(NOT srcs)
    continue()
  endif()
  set(exe stray_tests_${folder})
  add_executable(${exe} ${srcs})
  target_include_directories(${exe} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${exe} PRIVATE stray_app GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${exe} PRIVATE
    STRAY_EXE="$<TARGET_FILE:stray>"
    STRAY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    STRAY_SHARED_DATA_DIR="${STRAY_SHARED_DATA_DIR}")
  add_dependencies(${exe} stray)
  gtest_discover_tests(${exe} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  list(APPEND all_tests ${exe})
endforeach()
if(all_tests)
  add_custom_target(stray_tests DEPENDS ${all_tests})
endif()
