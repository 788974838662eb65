stray_library(plot DEPS stray::core stray::geometry stray::sensor opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
