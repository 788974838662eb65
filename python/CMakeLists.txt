# The Python module `stray` (docs/python.md): pybind11 bindings over the library folders, one
# bind_<topic>.cpp per topic, no logic of their own. Built with -DSTRAY_PYTHON=ON; importable from
# the build tree with PYTHONPATH=<build>/python, installed by `cmake --install` into
# <prefix>/${STRAY_PYTHON_INSTALL_DIR}.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# The static libraries go into a shared object: position-independent code.
foreach(lib core geometry optics raytrace albedo sensor plot study)
  if(TARGET stray_${lib})
    get_target_property(kind stray_${lib} TYPE)
    if(NOT kind STREQUAL "INTERFACE_LIBRARY")
      set_target_properties(stray_${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    endif()
  endif()
endforeach()

file(GLOB python_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
# NO_EXTRAS: no LTO (the static libraries are not LTO objects) and no strip.
pybind11_add_module(stray_python NO_EXTRAS ${python_srcs})
set_target_properties(stray_python PROPERTIES OUTPUT_NAME stray LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(stray_python PRIVATE stray::core stray::geometry stray::optics stray::raytrace stray::albedo
  stray::sensor stray::plot stray::study nlohmann_json::nlohmann_json fmt::fmt TBB::tbb)
target_include_directories(stray_python PRIVATE "${CMAKE_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/generated")
# The stubs beside the module, so that editors and `help` find them in the build tree too.
configure_file(stray.pyi "${CMAKE_CURRENT_BINARY_DIR}/stray.pyi" COPYONLY)

set(STRAY_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Install folder of the Python module, relative to CMAKE_INSTALL_PREFIX (Debian's dist-packages)")
install(TARGETS stray_python LIBRARY DESTINATION "${STRAY_PYTHON_INSTALL_DIR}")
install(FILES stray.pyi DESTINATION "${STRAY_PYTHON_INSTALL_DIR}")

# tests/python: pytest with the interpreter CMake found (Debian's, with numpy), the module from
# this tree, matplotlib headless, and the executable for the CLI comparisons.
if(STRAY_BUILD_TESTS)
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider "${CMAKE_SOURCE_DIR}/tests/python"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MPLBACKEND=Agg;STRAY_EXE=$<TARGET_FILE:stray>;STRAY_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()
