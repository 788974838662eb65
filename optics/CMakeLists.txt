stray_library(optics DEPS stray::core stray::geometry tomlplusplus::tomlplusplus fmt::fmt)
# The glass catalogue of the source tree (GlassCatalog::standard()).
target_compile_definitions(stray_optics PRIVATE
  STRAY_GLASS_CATALOG_PATH="${CMAKE_SOURCE_DIR}/assets/glass/glasses.toml")

# stray_tests_optics links stray_app, which does not use optics yet: link the optics library to it
# once tests/ has created it (at the end of the top-level directory). Remove this when stray_app
# links stray::optics.
function(stray_optics_link_tests)
  if(TARGET stray_tests_optics)
    target_link_libraries(stray_tests_optics PRIVATE stray::optics)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL stray_optics_link_tests)
