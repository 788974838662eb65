stray_library(raytrace DEPS stray::geometry stray::optics embree TBB::tbb)
