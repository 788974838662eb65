#pragma once
// The geometry of one albedo case: Earth sphere, satellite position, Sun direction and sensor
// boresight in one frame F (docs/model.md §2), plus the rotation that places the Earth-fixed
// reflectance map in that frame.
//
// Two ways to build it:
//  - orbit_frame_scene(): the orbit frame of docs/model.md §2 (X to the sub-satellite point, Z in the
//    plane of the boresight); G = (R+H)·X̂, boresight n1 = (−cos Φ0, 0, sin Φ0) with Φ0 = 90° + φ,
//    Sun at (θ_sun, Φ_sun) with ŝ = (cos Φ cos θ, cos Φ sin θ, sin Φ). The map is placed by the
//    sub-satellite point and either the heading of Ẑ there (azimuth from north towards east) or
//    the sub-solar point (the rotation taking X̂ and ŝ onto the two Earth-fixed points).
//  - vector_scene(): F is Earth-fixed itself (x to 0°N 0°E, y to 0°N 90°E, z to the North pole),
//    so the sub-satellite and sub-solar points are the directions of the satellite and the Sun.
//
// ψ (azimuth of a source about the boresight) is measured from `psi_reference`, by default the
// direction towards Earth's centre projected on the entrance plane (for a nadir boresight, the
// projection of frame Z, else of X), counter-clockwise seen from the front (right-handed about the
// boresight). ψ = 0 therefore points at the Earth's centre for an upward-tilted sensor.
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stray::albedo {

inline constexpr double kEarthRadiusM = 6378.3e3;       // docs/model.md §2
inline constexpr double kSolarConstantW_m2 = 1366.9;    // E_0
inline constexpr double kBandFraction = 0.65;           // f_band, 0.46–1.05 µm
inline constexpr double kBlackBodyRatio = 1.07;         // κ
inline constexpr double kBandSolarIrradianceW_m2 = kSolarConstantW_m2 * kBandFraction / kBlackBodyRatio;

struct AlbedoScene {
  double earth_radius_m = kEarthRadiusM;
  Eigen::Vector3d satellite_m{0, 0, 0};         // G in frame F
  Eigen::Vector3d sun_dir{1, 0, 0};             // unit vector towards the Sun, frame F
  Eigen::Vector3d boresight{0, 0, 1};           // unit entrance-plane normal n1, frame F
  Eigen::Vector3d psi_reference{1, 0, 0};       // unit, ⟂ boresight: ψ = 0
  Eigen::Matrix3d earth_from_frame = Eigen::Matrix3d::Identity();  // map lookup rotation
  double solar_irradiance_w_m2 = kBandSolarIrradianceW_m2;          // E_s

  double altitude_m() const { return satellite_m.norm() - earth_radius_m; }
  // Validates radius, altitude > 0, unit vectors; throws InputError naming `what`.
  void validate(const char* what) const;
};

// Where the map sits under an orbit-frame case.
struct MapPlacement {
  double subsatellite_lat_rad = 0.0;
  double subsatellite_lon_rad = 0.0;
  double heading_rad = 0.0;                  // azimuth of orbit-frame Z at the sub-satellite point
  std::optional<double> subsolar_lat_rad;    // if set (with lon), overrides heading
  std::optional<double> subsolar_lon_rad;
};

AlbedoScene orbit_frame_scene(double earth_radius_m, double altitude_m, double elevation_rad,
                              double sun_theta_rad, double sun_phi_rad, const MapPlacement& placement,
                              double solar_irradiance_w_m2 = kBandSolarIrradianceW_m2);

AlbedoScene vector_scene(const Eigen::Vector3d& satellite_m, const Eigen::Vector3d& sun_dir,
                         const Eigen::Vector3d& boresight, double earth_radius_m = kEarthRadiusM,
                         double solar_irradiance_w_m2 = kBandSolarIrradianceW_m2);

// Default ψ reference for a boresight at a satellite position (see the header comment).
Eigen::Vector3d default_psi_reference(const Eigen::Vector3d& satellite_m, const Eigen::Vector3d& boresight);

// Earth-fixed unit vector of a latitude/longitude.
Eigen::Vector3d direction_of_lat_lon(double lat_rad, double lon_rad);
// Latitude and longitude (radians) of an Earth-fixed direction.
void lat_lon_of_direction(const Eigen::Vector3d& d, double* lat_rad, double* lon_rad);

// Rotate every vector of the scene (and the map placement with it) by `rotation`: the physics
// must not change. Used by the invariance tests.
AlbedoScene rotated(const AlbedoScene& scene, const Eigen::Matrix3d& rotation);

// The Sun as a collimated source seen from G.
struct SunView {
  double off_axis_rad = 0.0;   // angle between boresight and Sun direction
  double psi_rad = 0.0;        // azimuth about the boresight, [0, 2π)
  bool blocked_by_earth = false;  // the line from G towards the Sun meets the Earth (eclipse)
  bool in_front = false;          // off_axis < 90°: the Sun is in front of the entrance plane
};
SunView sun_view(const AlbedoScene& scene);

}  // namespace stray::albedo
