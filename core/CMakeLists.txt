stray_library(core DEPS fmt::fmt)
