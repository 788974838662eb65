// The five shipped OpticStudio lenses (tests/data/lenses) traced through the Embree scene
// (raytrace/traced_lens.h) against two independent computations of the optics/ folder:
//  - EFL and BFL from a near-axis collimated ray (height 1 µm) traced through the scene, EFL =
//    −h/u' and BFL the axis crossing behind the last vertex, against the y–nu paraxial trace of
//    optics::analyse_paraxial (which shares no code with the scene's exact surfaces) to 0.1 %
//    (they agree to ~1e-7: the real ray's aberration at 1 µm);
//  - the on-axis spot RMS at the paraxial image plane of pupil-filling rays through the scene
//    against the reference real-ray trace (optics::trace_real_ray) of the same rays to 5 % (they
//    agree to ~1e-9: both are exact).
// The Cooke triplet has no DIAM lines: its apertures are the paraxial automatic ones of place_lens.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "optics/lens_file.h"
#include "optics/paraxial.h"
#include "optics/real_ray.h"
#include "raytrace/forward_path.h"
#include "raytrace/traced_lens.h"

namespace stray::raytrace {
namespace {

std::filesystem::path lens_data(const std::string& name) {
  return std::filesystem::path(STRAY_SOURCE_DIR) / "tests" / "data" / "lenses" / name;
}

struct Traced {
  optics::Prescription lens;
  TracedLens placed;
  std::unique_ptr<Scene> scene;
  PstProblem problem;
};

Traced trace_setup(const std::string& file, double wavelength_m) {
  Traced t;
  t.lens = optics::read_lens_file(lens_data(file));
  TracedLensOptions o;
  o.wavelength_m = wavelength_m;
  o.image_plane = ImagePlane::paraxial;
  o.mechanics = false;
  t.placed = place_lens(t.lens, o, 0.0);
  for (auto& s : t.placed.surfaces)
    if (s.kind == OpticalSurface::Kind::interface) s.reflectance = 0.0;  // every ray transmits
  t.scene = std::make_unique<Scene>(geometry::Mesh{}, t.placed.surfaces);
  t.problem.scene = t.scene.get();
  for (std::size_t i = 0; i < t.scene->part_count(); ++i) t.problem.materials.emplace_back(AbsorberScatter{}, "optical");
  t.problem.receiver = Receiver::traced_lens(0.01, t.placed.efl_m, geometry::FocalMask::disk(1.0), t.placed.geometry);
  return t;
}

// The lens-frame ray (origin, direction) through the scene: the detector point, and the last segment.
ChainEnd through_scene(const Traced& t, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Ray& last) {
  last = Ray{Eigen::Vector3d(o.x(), o.y(), t.placed.first_vertex_z_m - o.z()), Eigen::Vector3d(d.x(), d.y(), -d.z())};
  Rng rng(1, 2, 3);
  bool reflected = false;
  return follow_optics(t.problem, last, rng, reflected);
}

class ShippedLens : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedLens, ParaxialFiguresAndSpotAgreeWithTheOpticsFolder) {
  const std::string file = GetParam();
  const optics::Prescription lens0 = optics::read_lens_file(lens_data(file));
  const double wl = lens0.primary_wavelength_m();
  const Traced t = trace_setup(file, wl);
  const optics::ParaxialResult para = optics::analyse_paraxial(t.placed.prescription, wl);

  // EFL, BFL from a 1 µm-high collimated ray.
  const double h = 1e-6;
  Ray last;
  const ChainEnd end = through_scene(t, Eigen::Vector3d(0.0, h, -1e-3), Eigen::Vector3d(0, 0, 1), last);
  ASSERT_EQ(end.kind, ChainEnd::Kind::detector) << file;
  const Eigen::Vector3d d = last.direction;
  const double slope = d.y() / (-d.z());  // dy/dt in the lens frame
  const double efl = -h / slope;
  const double s_cross = -last.origin_m.y() / d.y();
  const double t_cross = t.placed.first_vertex_z_m - (last.origin_m.z() + s_cross * d.z());
  const double bfl = t_cross - t.placed.prescription.vertex_z_m(t.placed.prescription.surfaces.size() - 1);
  EXPECT_NEAR(efl, para.efl_m, 1e-3 * std::abs(para.efl_m)) << file;
  EXPECT_NEAR(bfl, para.bfl_m, 1e-3 * std::abs(para.bfl_m)) << file;

  // On-axis spot RMS at the paraxial image over the entrance pupil (a square grid clipped to it).
  const double image_t = para.paraxial_image_z_m;
  const double a = 0.5 * para.entrance_pupil_diameter_m;
  double sx = 0, sy = 0, sxx = 0, rx = 0, ry = 0, rxx = 0;
  int n = 0;
  for (int i = -12; i <= 12; ++i)
    for (int j = -12; j <= 12; ++j) {
      const double x = a * i / 12.0, y = a * j / 12.0;
      if (x * x + y * y > 0.98 * a * a) continue;
      const Eigen::Vector3d o = optics::collimated_ray_origin(t.placed.prescription, 0.0, x, y, para.entrance_pupil_z_m);
      const optics::RealRayResult ref =
          optics::trace_real_ray(t.placed.prescription, wl, o, Eigen::Vector3d(0, 0, 1), image_t);
      if (ref.fate != optics::RayFate::arrived) continue;
      const ChainEnd e = through_scene(t, o, Eigen::Vector3d(0, 0, 1), last);
      ASSERT_EQ(e.kind, ChainEnd::Kind::detector) << file;
      sx += e.point.x(), sy += e.point.y(), sxx += e.point.head<2>().squaredNorm();
      rx += ref.position_m.x(), ry += ref.position_m.y(), rxx += ref.position_m.head<2>().squaredNorm();
      ++n;
    }
  ASSERT_GT(n, 300) << file;
  const double rms = std::sqrt(std::max(0.0, sxx / n - (sx * sx + sy * sy) / (n * double(n))));
  const double ref_rms = std::sqrt(std::max(0.0, rxx / n - (rx * rx + ry * ry) / (n * double(n))));
  EXPECT_GT(ref_rms, 0.0) << file;
  EXPECT_NEAR(rms, ref_rms, 0.05 * ref_rms) << file;
}

INSTANTIATE_TEST_SUITE_P(TestData, ShippedLens,
                         ::testing::Values("singlet_thorlabs_LA1131-A.zmx", "doublet_thorlabs_AC254-100-A.zmx",
                                           "doublet_edmund_49270_utf16.zmx", "cooke_triplet_optiland_lens1.zmx",
                                           "double_gauss_US583336-2.zmx"));

}  // namespace
}  // namespace stray::raytrace
