# stray::app holds every subcommand (one app/cmd_<name>.cpp each, self-registering) and the
# writers; an OBJECT library so that no registration is dropped by the linker.
file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM app_srcs "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
add_library(stray_app OBJECT ${app_srcs})
add_library(stray::app ALIAS stray_app)
target_include_directories(stray_app PUBLIC "${CMAKE_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/generated")
target_link_libraries(stray_app PUBLIC stray::geometry stray::optics stray::raytrace stray::albedo stray::sensor stray::plot stray::study
  CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
# MPI lives in app/mpi_context.cpp only; STRAY_HAVE_MPI also tells the tests (mpi_cli_test).
if(STRAY_MPI)
  target_link_libraries(stray_app PUBLIC MPI::MPI_CXX)
  target_compile_definitions(stray_app PUBLIC STRAY_HAVE_MPI=1)
endif()

# The 6-element lens `stray bench` traces (assets/lenses/README.md).
target_compile_definitions(stray_app PRIVATE STRAY_LENS_DIR="${CMAKE_SOURCE_DIR}/assets/lenses")

add_executable(stray main.cpp)
target_link_libraries(stray PRIVATE stray_app)
