#include "raytrace/top_paths.h"

#include <algorithm>

#include "core/error.h"
#include "core/work_share.h"
#include "raytrace/block_runner.h"
#include "raytrace/forward_estimator.h"

namespace stray::raytrace {

void PathRecorder::start(std::uint64_t path, const Eigen::Vector3d& source_point_m) {
  path_ = path;
  branch_ = 0;
  prefix_.clear();
  prefix_.push_back({source_point_m, -1});
}

void PathRecorder::score(const Eigen::Vector3d& end_m, double value, int order) {
  // The prefix holds the source point and the vertices so far; a score of the lumped lens
  // scatter counts its pupil event in `order`, so the prefix is taken whole.
  const std::size_t n = std::min(prefix_.size(), static_cast<std::size_t>(order) + 1);
  if (value > 0) on_score(std::span<const PathVertex>(prefix_).first(n), end_m, value, order);
  ++branch_;
}

double TopPaths::top_share() const {
  if (!(pst > 0)) return 0.0;
  double sum = 0;
  for (const RecordedPath& p : paths) sum += p.pst;
  return sum / pst;
}

namespace {

// The strict order of the kept paths: larger score first, then lower path index, then branch.
bool better(double a_value, std::uint64_t a_path, int a_branch, const RecordedPath& b) {
  if (a_value != b.pst) return a_value > b.pst;
  if (a_path != b.path) return a_path < b.path;
  return a_branch < b.branch;
}
bool better(const RecordedPath& a, const RecordedPath& b) { return better(a.pst, a.path, a.branch, b); }

// The K best of what it is offered (pst holds the raw score until the end), as a heap whose
// front is the worst kept.
class Keeper : public PathRecorder {
 public:
  explicit Keeper(std::size_t k) : k_(k) {}
  void offer(RecordedPath&& p) {
    if (heap_.size() == k_ && !better(p, heap_.front())) return;
    if (heap_.size() == k_) {
      std::pop_heap(heap_.begin(), heap_.end(), cmp);
      heap_.pop_back();
    }
    heap_.push_back(std::move(p));
    std::push_heap(heap_.begin(), heap_.end(), cmp);
  }
  void merge_into(Keeper& other) {
    for (RecordedPath& p : heap_) other.offer(std::move(p));
    heap_.clear();
  }
  std::vector<RecordedPath> sorted() {
    std::vector<RecordedPath> out = std::move(heap_);
    std::sort(out.begin(), out.end(), [](const RecordedPath& a, const RecordedPath& b) { return better(a, b); });
    return out;
  }

 protected:
  void on_score(std::span<const PathVertex> prefix, const Eigen::Vector3d& end_m, double value, int order) override {
    if (heap_.size() == k_ && !better(value, path_, branch_, heap_.front())) return;  // before any copy
    RecordedPath p;
    p.path = path_;
    p.branch = branch_;
    p.order = order;
    p.pst = value;
    p.vertices.assign(prefix.begin(), prefix.end());
    p.vertices.push_back({end_m, -1});
    offer(std::move(p));
  }

 private:
  // Heap order: the worst kept at the front.
  static bool cmp(const RecordedPath& a, const RecordedPath& b) { return better(a, b); }
  std::size_t k_;
  std::vector<RecordedPath> heap_;
};

}  // namespace

TopPaths trace_top_paths(const PstProblem& problem, const SourceDirection& direction, const PstOptions& options,
                         std::size_t k) {
  STRAY_CHECK(problem.scene != nullptr && k >= 1);
  if (problem.receiver.traced())
    throw_input_error("stray paths: recording paths through a traced lens is not supported; use the exit receiver or "
                      "the ideal lens");
  // Angle 0 of a one-direction forward curve: estimate_forward's own paths and scores.
  const ForwardBlocks tracer(problem, std::span<const SourceDirection>(&direction, 1), options, true);
  Keeper best(k);
  std::mutex best_mutex;
  std::vector<Tally> totals(1, Tally(options.max_order, problem.tally_part_count()));
  BlockRun run;
  run.n_blocks = (options.paths_per_angle + kPathsPerBlock - 1) / kPathsPerBlock;
  run.checkpoint = false;  // the recorder keeps the paths beside the tallies: always traced again
  run.progress = options.progress;
  run.trace = [&](std::uint64_t block, std::size_t, std::span<Tally> tally) {
    Keeper local(k);
    tracer.trace(0, block, tally[0], &local);
    const std::lock_guard<std::mutex> lock(best_mutex);
    local.merge_into(best);
  };
  const std::uint64_t blocks = run_blocks(run, totals);
  const WorkShare& share = work_share();
  if (share.distributed()) {
    // Under MPI each rank kept the best of its own blocks: every rank writes its K into its own
    // rows of one table, the element-wise sum over ranks (each element non-zero on one rank only,
    // so exact) gives every rank all of them, and each keeps the K best of those, the same set as
    // one process.
    const std::size_t max_vertices = static_cast<std::size_t>(options.max_order) + 2;
    const std::size_t stride = 6 + 4 * max_vertices;  // present, path, branch, order, pst, vertices; x y z part each
    std::vector<double> table(static_cast<std::size_t>(share.ranks) * k * stride, 0.0);
    const std::vector<RecordedPath> mine = best.sorted();
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const RecordedPath& p = mine[i];
      STRAY_CHECK(p.vertices.size() <= max_vertices);
      double* row = &table[(static_cast<std::size_t>(share.rank) * k + i) * stride];
      row[0] = 1.0;
      row[1] = static_cast<double>(p.path);
      row[2] = p.branch;
      row[3] = p.order;
      row[4] = p.pst;
      row[5] = static_cast<double>(p.vertices.size());
      for (std::size_t v = 0; v < p.vertices.size(); ++v) {
        row[6 + 4 * v] = p.vertices[v].point_m.x();
        row[7 + 4 * v] = p.vertices[v].point_m.y();
        row[8 + 4 * v] = p.vertices[v].point_m.z();
        row[9 + 4 * v] = p.vertices[v].part;
      }
    }
    share.sum_across_ranks(table);
    Keeper all(k);
    for (std::size_t r = 0; r < table.size() / stride; ++r) {
      const double* row = &table[r * stride];
      if (row[0] != 1.0) continue;
      RecordedPath p;
      p.path = static_cast<std::uint64_t>(row[1]);
      p.branch = static_cast<int>(row[2]);
      p.order = static_cast<int>(row[3]);
      p.pst = row[4];
      for (std::size_t v = 0; v < static_cast<std::size_t>(row[5]); ++v)
        p.vertices.push_back({Eigen::Vector3d(row[6 + 4 * v], row[7 + 4 * v], row[8 + 4 * v]), static_cast<int>(row[9 + 4 * v])});
      all.offer(std::move(p));
    }
    best = std::move(all);
  }
  TopPaths out;
  out.paths_traced = std::min(options.paths_per_angle, blocks * kPathsPerBlock);
  const Estimate e = estimate_from_sums(totals[0].sum, totals[0].sum_sq, totals[0].paths);
  out.pst = e.mean;
  out.pst_err = e.std_error;
  out.paths = best.sorted();
  for (RecordedPath& p : out.paths) p.pst /= static_cast<double>(out.paths_traced);
  return out;
}

}  // namespace stray::raytrace
