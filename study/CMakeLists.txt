stray_library(study DEPS stray::core stray::geometry stray::optics stray::raytrace stray::albedo stray::sensor stray::plot
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt TBB::tbb ${STRAY_NLOPT_TARGET})
