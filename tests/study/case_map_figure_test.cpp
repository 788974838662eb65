// The picture of `stray albedo map` (study/case_map_figure.h): one panel holding the resampled
// reflectance (columns × columns/2 pixels) with the visible cap, the terminator and — when the
// entrance plane meets the Earth — its edge as overlays, the sub-satellite and sub-solar points as
// marks, and the night side darkened (a uniform map is darker at the antisolar point than at the
// sub-solar point).
#include "study/case_map_figure.h"

#include <gtest/gtest.h>

#include "albedo/albedo_scene.h"
#include "core/units.h"

namespace stray::study {
namespace {

TEST(CaseMapFigure, OverlaysMarksAndNightSide) {
  albedo::MapPlacement place;
  const albedo::AlbedoScene scene =
      albedo::orbit_frame_scene(albedo::kEarthRadiusM, 700e3, deg_to_rad(30), 0.0, 0.0, place);
  const albedo::CaseGeometry geo = albedo::case_geometry(scene);
  ASSERT_TRUE(geo.plane_meets_earth);
  CaseMapSpec spec;
  spec.altitude_km = 700;
  spec.elevation_deg = 30;
  spec.columns = 360;
  const plot::Figure fig = case_map_figure(albedo::ReflectanceGrid::constant(0.5, "uniform 0.5"), geo, spec);
  ASSERT_EQ(fig.axes_count(), 1);
  const plot::Axes& ax = fig.axes();
  ASSERT_TRUE(ax.image.has_value());
  EXPECT_EQ(ax.image->bgr.cols, 360);
  EXPECT_EQ(ax.image->bgr.rows, 180);
  EXPECT_EQ(ax.polylines.size(), 3u);
  EXPECT_EQ(ax.points.size(), 2u);
  EXPECT_NE(fig.title().find("H = 700 km"), std::string::npos);
  // Sun over 0°N 0°E: the pixel there is lit, the one at 0°N 180°E (column 0 edge) is dark.
  const cv::Vec3b day = ax.image->bgr.at<cv::Vec3b>(90, 180), night = ax.image->bgr.at<cv::Vec3b>(90, 0);
  EXPECT_GT(day[0] + day[1] + day[2], night[0] + night[1] + night[2]);
}

}  // namespace
}  // namespace stray::study
