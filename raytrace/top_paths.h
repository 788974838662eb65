#pragma once
// The paths that carry the most light to the receiver (issue 17, `stray paths`, docs/model.md
// §1.12): forward paths with next-event estimation at one source direction, as estimate_forward
// traces them (the same paths, scores and total), with each score's path recorded: the source
// point, every scatter vertex and its part, and the point where the light reaches the receiver's
// aperture plane (the next-event connection's end, or the crossing of the aperture disk). A
// forward path that scores at several vertices gives several recorded paths (its branches), one
// per score. The K largest scores are kept, ordered by score, then path index, then branch: a
// strict order, so the set does not depend on the thread count.
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "raytrace/collimated_source.h"
#include "raytrace/pst_problem.h"

namespace stray::raytrace {

struct PathVertex {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  int part = -1;  // the mesh part scattered at; -1 for the source point and the receiver point
};

struct RecordedPath {
  std::uint64_t path = 0;  // forward path index (Rng(seed, 0, path))
  int branch = 0;          // which of the path's scores (0: its first)
  int order = 0;           // scatter events
  double pst = 0.0;        // its share of the PST estimate: score / paths traced
  std::vector<PathVertex> vertices;  // source point, order scatter vertices, receiver point
};

// Records the scores of the path being traced (raytrace/forward_path.h PathContext::recorder).
class PathRecorder {
 public:
  virtual ~PathRecorder() = default;
  void start(std::uint64_t path, const Eigen::Vector3d& source_point_m);
  void vertex(const Eigen::Vector3d& point_m, int part) { prefix_.push_back({point_m, part}); }
  // A score `value` (PST units) of the light that reaches the receiver at `end_m` after `order`
  // scatter events (the first `order` recorded vertices).
  void score(const Eigen::Vector3d& end_m, double value, int order);

 protected:
  virtual void on_score(std::span<const PathVertex> prefix, const Eigen::Vector3d& end_m, double value, int order) = 0;
  std::uint64_t path_ = 0;
  int branch_ = 0;

 private:
  std::vector<PathVertex> prefix_;
};

struct TopPaths {
  std::vector<RecordedPath> paths;  // the K largest, largest first
  double pst = 0.0, pst_err = 0.0;  // the forward estimate of the PST at this direction (all scores)
  std::uint64_t paths_traced = 0;
  double top_share() const;  // Σ paths' pst / pst (0 when no light)
};

// k ≥ 1. Refuses (InputError) a traced-lens receiver. options.paths_per_angle paths, seed, max
// order, roulette as for estimate_forward; progress as in options.
TopPaths trace_top_paths(const PstProblem& problem, const SourceDirection& direction, const PstOptions& options,
                         std::size_t k);

}  // namespace stray::raytrace
