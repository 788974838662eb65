stray_library(sensor DEPS stray::geometry)
