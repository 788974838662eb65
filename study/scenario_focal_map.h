#pragma once
// The focal-plane map of a scenario's albedo case (`stray render --scenario`): the source as a
// mixture of collimated beams with their irradiances in W/m² — the sunlit visible Earth cells
// carrying their normal irradiance E_n,k (albedo/earth_source.h), or the Sun alone (one beam of E_s
// from its direction; none when the Earth blocks it or it is behind the entrance plane) — traced
// through the scenario's baffle and lens onto its focal receiver
// (raytrace::estimate_focal_map_mixture), each pixel in W/m². An unlit case gives a zero map.
#include "albedo/albedo_scene.h"
#include "albedo/earth_source.h"
#include "geometry/focal_mask.h"
#include "raytrace/focal_map.h"
#include "study/run_setup.h"

namespace stray::study {

enum class MapSource { earth, sun };

struct ScenarioFocalMap {
  raytrace::FocalMapResult map;
  albedo::EarthSource source;  // the beams traced
  albedo::SunView sun_seen;    // where the Sun is, for either source
  double cell_step_rad = 0;    // the Earth cells' grid step
};

// The map's width when none is given (`stray render`, the Python module's focal_map): the focal
// mask with a 25 % margin, or with a collimated source at θ its direct spot −f·tanθ with the same.
double default_map_width_m(const geometry::FocalMask& mask, double focal_length_m, double theta_rad = 0.0);

// `options` gives the paths, max order and seed; `spec` the map's pixels and extent.
ScenarioFocalMap scenario_focal_map(const RunSetup& setup, double altitude_km, double elevation_deg, MapSource which,
                                    const raytrace::PstOptions& options, const raytrace::FocalMapSpec& spec);

}  // namespace stray::study
