// The lens's mechanical parts (optics/lens_mechanics.h) against closed forms:
//  - an inscribed N-gon of radius ρ has perimeter 2Nρ sin(π/N) and area (N/2) ρ² sin(2π/N), so the
//    edge cylinder's lateral area is 2Nρ sin(π/N)·h (h the edge thickness, from the front rim
//    t = sag_1(SD) to the back rim t = thickness + sag_2(SD)) and a flat annulus's area is
//    (N/2) sin(2π/N)(ρ2² − ρ1²): within a factor 1/cos²(π/N) below 2πρh and π(ρ2² − ρ1²);
//    the stop's hole is circumscribed: area N tan(π/N) SD²;
//  - an element's edge part is closed except along the two rings where the optical caps meet it:
//    2N open edges;
//  - surface 1 just touches z = −gap: at its vertex when convex, at its rim when concave;
//  - part names and element runs for a singlet, a cemented doublet (one element of three surfaces)
//    and a lens with an air-to-air stop; every vertex inside the barrel;
//  - bad input (no semi-diameter, a mirror, a negative edge thickness, a barrel no wider than the
//    glass, a bottom above the lens) is an InputError saying so, with the numbers in mm.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/units.h"
#include "geometry/mesh_checks.h"
#include "geometry/solid_of_revolution.h"
#include "optics/glass_catalog.h"
#include "optics/lens_mechanics.h"
#include "tests/optics/test_files.h"

namespace stray::optics {
namespace {

using testing::make_surface;

constexpr int kSegments = 64;  // coarse, so that the polygon factor is visible (1 − cos(π/64) ≈ 1.2e-3)

Material glass(const char* name) { return material_from_name(name, GlassCatalog::standard()); }

// The CLI.md example: R 51.68 mm, 4 mm of N-BK7, SD 12.7 mm, plane rear, 97 mm to the image.
Prescription plano_convex(double back_sd_m = 0.0127) {
  Prescription p;
  p.surfaces.push_back(make_surface(0.05168, 0.004, glass("N-BK7"), 0.0127));
  p.surfaces.push_back(make_surface(INFINITY, 0.097, Material::air(), back_sd_m));
  p.surfaces[0].is_stop = true;
  return p;
}

// Thorlabs AC254-100-A: N-BK7 / SF5, cemented, SD 12.7 mm.
Prescription doublet() {
  Prescription p;
  p.surfaces.push_back(make_surface(1.0 / 15.93625498007969800, 0.004, glass("N-BK7"), 0.0127));
  p.surfaces.push_back(make_surface(-1.0 / 21.87705097352880100, 0.0025, glass("SF5"), 0.0127));
  p.surfaces.push_back(make_surface(-1.0 / 7.798487093503899700, 0.09706800996493, Material::air(), 0.0127));
  return p;
}

// A plane stop 5 mm in front of the singlet.
Prescription stopped_singlet() {
  Prescription p = plano_convex();
  p.surfaces[0].is_stop = false;
  Surface stop = make_surface(INFINITY, 0.005, Material::air(), 0.008);
  stop.is_stop = true;
  p.surfaces.insert(p.surfaces.begin(), stop);
  return p;
}

LensPlacement placement_for(const Prescription& p, double gap_m = 0.001, double barrel_radius_m = 0.015) {
  LensPlacement at;
  at.first_vertex_z_m = first_vertex_z_for_gap(p, gap_m);
  at.barrel_radius_m = barrel_radius_m;
  at.top_z_m = 0.0;
  at.bottom_z_m = at.first_vertex_z_m - p.image_plane_z_m();
  return at;
}

double sag(double radius_m, double r_m) { return radius_m - std::copysign(std::sqrt(radius_m * radius_m - r_m * r_m), radius_m); }

const geometry::Part& part(const geometry::Mesh& mesh, const std::string& name) {
  const auto it = std::find_if(mesh.parts.begin(), mesh.parts.end(), [&](const geometry::Part& p) { return p.name == name; });
  if (it == mesh.parts.end()) throw std::runtime_error("no part " + name);
  return *it;
}

double area(const geometry::Part& p) {
  double a = 0.0;
  for (const auto& t : p.triangles)
    a += 0.5 * (p.vertices_m[t[1]] - p.vertices_m[t[0]]).cross(p.vertices_m[t[2]] - p.vertices_m[t[0]]).norm();
  return a;
}

std::vector<std::string> names(const geometry::Mesh& mesh) {
  std::vector<std::string> out;
  for (const auto& p : mesh.parts) out.push_back(p.name);
  return out;
}

double cylinder_area(double rho, double h, int n) { return 2.0 * n * rho * std::sin(kPi / n) * h; }
double annulus_area(double r1, double r2, int n) { return 0.5 * n * std::sin(2.0 * kPi / n) * (r2 * r2 - r1 * r1); }

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(LensMechanics, EdgeCylinderAreaIsTwoPiRhoH) {
  const Prescription p = plano_convex();
  const geometry::Mesh mesh = lens_mechanics_mesh(p, placement_for(p), kSegments);
  const double rho = 0.0127, h = 0.004 - sag(0.05168, rho);  // ≈ 2.415 mm
  const double got = area(part(mesh, "lens_edge_1"));  // no flats: both SDs equal the edge radius
  EXPECT_NEAR(got, cylinder_area(rho, h, kSegments), 1e-12 * got);
  const double nominal = 2.0 * kPi * rho * h, pf = geometry::polygon_factor(kSegments);
  EXPECT_LT(got, nominal);
  EXPECT_GT(got, nominal / pf);
}

TEST(LensMechanics, FlatAnnulusAreaIsPiDeltaRSquared) {
  const Prescription p = plano_convex(0.010);  // the plane rear's clear aperture is smaller than the edge
  const double rb = 0.015;
  const geometry::Mesh mesh = lens_mechanics_mesh(p, placement_for(p, 0.001, rb), kSegments);
  const double rho = 0.0127, h = 0.004 - sag(0.05168, rho), pf = geometry::polygon_factor(kSegments);
  const double flat = area(part(mesh, "lens_edge_1")) - cylinder_area(rho, h, kSegments);
  EXPECT_NEAR(flat, annulus_area(0.010, rho, kSegments), 1e-9 * flat);
  const double nominal = kPi * (rho * rho - 0.010 * 0.010);
  EXPECT_LT(flat, nominal);
  EXPECT_GT(flat, nominal / (pf * pf));
  // The mount: one annulus from the edge radius to the barrel at each edge plane.
  const double mount = 2.0 * annulus_area(rho, rb, kSegments);
  EXPECT_NEAR(area(part(mesh, "lens_mount_1")), mount, 1e-9 * mount);
  // The barrel: the cylinder from the top to the detector.
  const LensPlacement at = placement_for(p, 0.001, rb);
  const double barrel = cylinder_area(rb, at.top_z_m - at.bottom_z_m, kSegments);
  EXPECT_NEAR(area(part(mesh, "barrel")), barrel, 1e-9 * barrel);
}

TEST(LensMechanics, EdgePartIsOpenOnlyWhereTheCapsMeetIt) {
  for (const Prescription& p : {plano_convex(), plano_convex(0.010), doublet()}) {
    const geometry::Mesh mesh = lens_mechanics_mesh(p, placement_for(p), kSegments);
    geometry::Mesh edge;
    edge.parts.push_back(part(mesh, "lens_edge_1"));
    const geometry::MeshReport report = geometry::check_mesh(edge);
    EXPECT_EQ(report.open_edges, 2u * kSegments);
    EXPECT_EQ(report.nonmanifold_edges, 0u);
    EXPECT_EQ(report.degenerate_triangles, 0u);
  }
}

TEST(LensMechanics, SingletPartsAndElement) {
  const Prescription p = plano_convex();
  const std::vector<LensElement> elements = lens_elements(p);
  ASSERT_EQ(elements.size(), 1u);
  EXPECT_EQ(elements[0].first_surface, 0u);
  EXPECT_EQ(elements[0].last_surface, 1u);
  EXPECT_DOUBLE_EQ(elements[0].edge_radius_m, 0.0127);
  // The stop is on the glass: no stop part.
  EXPECT_EQ(names(lens_mechanics_mesh(p, placement_for(p), kSegments)),
            (std::vector<std::string>{"lens_edge_1", "lens_mount_1", "barrel"}));
}

TEST(LensMechanics, CementedDoubletIsOneElementOfThreeSurfaces) {
  Prescription p = doublet();
  p.surfaces[1].semi_diameter_m = 0.0130;  // the cemented interface the widest: it sets the edge radius
  const std::vector<LensElement> elements = lens_elements(p);
  ASSERT_EQ(elements.size(), 1u);
  EXPECT_EQ(elements[0].first_surface, 0u);
  EXPECT_EQ(elements[0].last_surface, 2u);
  EXPECT_DOUBLE_EQ(elements[0].edge_radius_m, 0.0130);
  EXPECT_EQ(names(lens_mechanics_mesh(p, placement_for(p), kSegments)),
            (std::vector<std::string>{"lens_edge_1", "lens_mount_1", "barrel"}));
  // Two singlets in a row are two elements.
  Prescription two = plano_convex();
  two.surfaces[1].thickness_m = 0.002;
  for (const Surface& s : plano_convex().surfaces) two.surfaces.push_back(s);
  EXPECT_EQ(lens_elements(two).size(), 2u);
  EXPECT_EQ(names(lens_mechanics_mesh(two, placement_for(two), kSegments)),
            (std::vector<std::string>{"lens_edge_1", "lens_mount_1", "lens_edge_2", "lens_mount_2", "barrel"}));
}

TEST(LensMechanics, AirStopSurfaceGetsAStopAnnulus) {
  const Prescription p = stopped_singlet();
  const double rb = 0.015;
  const LensPlacement at = placement_for(p, 0.001, rb);
  const geometry::Mesh mesh = lens_mechanics_mesh(p, at, kSegments);
  EXPECT_EQ(names(mesh), (std::vector<std::string>{"lens_edge_1", "lens_mount_1", "stop", "barrel"}));
  const auto elements = lens_elements(p);
  ASSERT_EQ(elements.size(), 1u);
  EXPECT_EQ(elements[0].first_surface, 1u);
  // The hole is circumscribed (never narrower than the SD), the outside inscribed in the barrel.
  const geometry::Part& stop = part(mesh, "stop");
  const double expected = 0.5 * kSegments * std::sin(2.0 * kPi / kSegments) * rb * rb -
                          kSegments * std::tan(kPi / kSegments) * 0.008 * 0.008;
  EXPECT_NEAR(area(stop), expected, 1e-9 * expected);
  for (const auto& v : stop.vertices_m) EXPECT_NEAR(v.z(), at.first_vertex_z_m, 1e-15);  // a plane at the first vertex
}

TEST(LensMechanics, FirstVertexForGapOfAConvexSurfaceIsAtTheGap) {
  const Prescription p = plano_convex();
  EXPECT_DOUBLE_EQ(first_vertex_z_for_gap(p, 0.002), -0.002);
}

TEST(LensMechanics, FirstVertexForGapOfAConcaveSurfaceLowersTheVertexBySag) {
  Prescription p;
  p.surfaces.push_back(make_surface(-0.05, 0.003, glass("N-BK7"), 0.010));
  p.surfaces.push_back(make_surface(-0.03, 0.05, Material::air(), 0.010));
  const double s = sag(-0.05, 0.010);  // ≈ −1.010 mm: the rim stands above the vertex
  ASSERT_LT(s, 0.0);
  const double zv = first_vertex_z_for_gap(p, 0.002);
  EXPECT_NEAR(zv, -0.002 + s, 1e-15);
  EXPECT_NEAR(zv - p.surfaces[0].sag_m(0.010), -0.002, 1e-15);  // the rim just touches z = −gap
}

TEST(LensMechanics, EveryVertexLiesWithinTheBarrel) {
  for (const Prescription& p : {plano_convex(0.010), doublet(), stopped_singlet()}) {
    const LensPlacement at = placement_for(p, 0.001, 0.014);
    const geometry::Mesh mesh = lens_mechanics_mesh(p, at, kSegments);
    for (const auto& part : mesh.parts)
      for (const auto& v : part.vertices_m) {
        EXPECT_LE(v.z(), at.top_z_m) << part.name;
        EXPECT_GE(v.z(), at.bottom_z_m) << part.name;
        EXPECT_LE(std::hypot(v.x(), v.y()), at.barrel_radius_m * (1.0 + 1e-12)) << part.name;
      }
  }
}

TEST(LensMechanics, ErrorsNameTheProblem) {
  Prescription no_sd = plano_convex();
  no_sd.surfaces[1].semi_diameter_m.reset();
  EXPECT_THROW(lens_elements(no_sd), InputError);
  const std::string sd_message = message_of([&] { lens_elements(no_sd); });
  EXPECT_NE(sd_message.find("surface 2"), std::string::npos) << sd_message;
  EXPECT_NE(sd_message.find("every clear aperture"), std::string::npos) << sd_message;
  EXPECT_NE(sd_message.find("DIAM"), std::string::npos) << sd_message;
  EXPECT_NE(sd_message.find("semi_diameter_mm"), std::string::npos) << sd_message;

  Prescription mirror = plano_convex();
  mirror.surfaces[1].material = Material::mirror();
  mirror.surfaces[1].thickness_m = -0.097;
  const std::string mirror_message = message_of([&] { lens_mechanics_mesh(mirror, {0.0, 0.015, 0.0, -1.0}); });
  EXPECT_NE(mirror_message.find("a catadioptric lens is not traced yet"), std::string::npos) << mirror_message;

  // Biconvex R ±20 mm, 1 mm thick at the centre, SD 10 mm: rims 2.679 mm in front of and behind the
  // vertices, an edge thickness of 1 − 2·2.679 = −4.359 mm.
  Prescription thin;
  thin.surfaces.push_back(make_surface(0.020, 0.001, glass("N-BK7"), 0.010));
  thin.surfaces.push_back(make_surface(-0.020, 0.03, Material::air(), 0.010));
  const std::string thin_message = message_of([&] { lens_mechanics_mesh(thin, placement_for(thin)); });
  EXPECT_NE(thin_message.find("negative edge thickness of -4.3590 mm"), std::string::npos) << thin_message;

  const Prescription p = plano_convex();
  const std::string barrel_message = message_of([&] { lens_mechanics_mesh(p, placement_for(p, 0.001, 0.0127)); });
  EXPECT_NE(barrel_message.find("barrel radius 12.7000 mm must be larger than the edge radius 12.7000 mm"), std::string::npos)
      << barrel_message;

  LensPlacement high = placement_for(p);
  high.bottom_z_m = high.first_vertex_z_m - 0.003;  // above the plane rear at 4 mm
  const std::string bottom_message = message_of([&] { lens_mechanics_mesh(p, high); });
  EXPECT_NE(bottom_message.find("below the barrel bottom"), std::string::npos) << bottom_message;
  EXPECT_NE(bottom_message.find(fmt::format("{:.4f} mm", high.bottom_z_m * kMToMm)), std::string::npos) << bottom_message;
}

}  // namespace
}  // namespace stray::optics
