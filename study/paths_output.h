#pragma once
// The outputs of `stray paths` (issue 17, docs/model.md §1.12): the recorded top paths
// (raytrace/top_paths.h) as a glTF 2.0 scene (the baffle semi-transparent, the receiver disk,
// the paths as lines coloured by scatter order), as a CSV of their vertices, and as a meridional
// view (the baffle cut by the plane through the axis and the source azimuth, the paths projected
// onto it).
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "plot/figure.h"
#include "raytrace/collimated_source.h"
#include "raytrace/top_paths.h"

namespace stray::study {

// Linear RGBA of the lines of scatter order k (0: direct) in the scene; the PNG uses the plot
// palette's colour of the same index.
std::array<double, 4> order_rgba(int order);

// The glTF scene: the mesh's parts (grey, alpha 0.25), a disk "receiver" of receiver_radius_m in
// z = 0 (dark grey, alpha 0.6), and one line set "order_K" per scatter order present. Atomic.
void write_paths_scene(const std::filesystem::path& path, const geometry::Mesh& mesh, double receiver_radius_m,
                       const raytrace::TopPaths& top);

// path_rank,path,branch,order,vertex,part,x_mm,y_mm,z_mm,pst: one row per vertex (the source point
// and the receiver point have part "source" and "receiver"), paths by rank (1: the largest). Atomic.
void write_paths_csv(const std::filesystem::path& path, const raytrace::TopPaths& top,
                     const std::vector<std::string>& part_names);

// The meridional view of the paths at `direction`: x′ = x cos ψ + y sin ψ against z, in mm.
plot::Figure paths_figure(const geometry::Mesh& mesh, const raytrace::TopPaths& top, const raytrace::SourceDirection& direction,
                          double receiver_radius_m);

}  // namespace stray::study
