stray_library(optics DEPS stray::core stray::geometry tomlplusplus::tomlplusplus fmt::fmt)
# The glass catalogue of the source tree (GlassCatalog::standard()).
target_compile_definitions(stray_optics PRIVATE
  STRAY_GLASS_CATALOG_PATH="${CMAKE_SOURCE_DIR}/assets/glass/glasses.toml")
