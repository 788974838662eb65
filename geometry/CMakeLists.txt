stray_library(geometry DEPS stray::core Eigen3::Eigen assimp::assimp fmt::fmt)
