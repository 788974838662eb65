#include "raytrace/forward_estimator.h"

#include "raytrace/adjoint_estimator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/units.h"
#include "core/work_share.h"
#include "raytrace/block_runner.h"
#include "raytrace/forward_path.h"
#include "raytrace/scatter_frame.h"
#include "raytrace/tally_reduce.h"

namespace stray::raytrace {
namespace {

// Lumped lens scatter: BSDF sampling at a pupil crossing only when the specular direction lands
// within this many direction cosines of the mask's bounding box (score_pupil below).
constexpr double kBsdfReach = 0.05;

}  // namespace

// The exit and ideal-lens receivers: a path ends where it crosses the aperture disk.
void trace_ideal_path(const PathContext& c, Ray ray, Rng& rng, Tally& tally) {
  const Scene& scene = *c.problem.scene;
  const Receiver& receiver = c.problem.receiver;
  const LensScatter* lens = receiver.lens_scatter();  // the ideal lens's lumped scatter, if any
  PathScore score;
  // end: where the scored light reaches the aperture plane (for PathContext::recorder).
  auto add = [&](double value, int order, std::size_t part, const Eigen::Vector3d& direction, Mechanism mechanism,
                 const Eigen::Vector3d& end) {
    const double v = value * c.score_scale;
    if (c.hook) (*c.hook)(receiver.landing_point_m(direction), v, order);
    if (c.recorder) c.recorder->score(end, v, order);
    if (order == 0) {
      score.direct += v;
    } else {
      score.scattered += v;
      tally.by_part[part] += v;
    }
    tally.by_order[static_cast<std::size_t>(order)] += v;
    tally.by_mechanism[static_cast<std::size_t>(mechanism)] += v;
  };
  auto add_specular = [&](double value, int order, int part, const Eigen::Vector3d& direction, const Eigen::Vector3d& end) {
    add(value, order, static_cast<std::size_t>(std::max(part, 0)), direction,
        order == 0 ? Mechanism::direct : Mechanism::baffle, end);
  };
  // Light of direction d_in crossing the pupil with weight w (already weighted against the other
  // technique that reaches the pupil) scattered by the lumped lens scatter onto the mask: next-event
  // estimation (a uniform mask point: every direction to it lands there) and BSDF sampling, by the
  // balance heuristic; each term's share goes to its own part. No ray: the ideal lens is behind.
  auto score_pupil = [&](double w, int order, const Eigen::Vector3d& d_in, const Eigen::Vector3d& pupil_point) {
    const double fl = receiver.focal_length_m(), area = receiver.mask().area_m2();
    const LensScatter::Incident in = lens->incident(d_in);
    if (!(in.tis > 0)) return;
    auto mask_pdf = [&](const Eigen::Vector3d& d) { const double cg = -d.z(); return fl * fl / (area * cg * cg * cg); };
    std::array<double, LensScatter::kMaxTerms> per_term{};
    auto split = [&](double value, double total, const Eigen::Vector3d& d) {
      for (std::size_t i = 0; i < lens->term_count(); ++i)
        if (per_term[i] > 0)
          add(value * per_term[i] / total, order, c.problem.lens_scatter_part(i), d, Mechanism::optics_scatter, pupil_point);
    };
    // BSDF sampling only where the lobe's core can fall on the mask: the specular direction within
    // kBsdfReach (in direction cosines) of the mask's bounding box. A rule on d_in alone, so the
    // estimate stays unbiased; elsewhere the BSDF is smooth over the mask and NEE alone does well.
    const Eigen::Vector2d spec = receiver.landing_point_m(d_in);
    const auto box = receiver.mask().bounds_m();  // xmin, ymin, xmax, ymax on the focal plane
    const double reach = kBsdfReach * fl;
    const bool sample_bsdf = d_in.z() < 0 && spec.x() > box[0] - reach && spec.x() < box[2] + reach &&
                             spec.y() > box[1] - reach && spec.y() < box[3] + reach;
    const Eigen::Vector2d m = receiver.mask().sample_uniform(rng.uniform(), rng.uniform());
    const Eigen::Vector3d d = Eigen::Vector3d(m.x(), m.y(), -fl).normalized();
    const double bsdf = lens->eval(in, d, per_term.data());
    if (bsdf > 0) {
      const double p_m = mask_pdf(d), p_b = sample_bsdf ? bsdf * (-d.z()) / in.tis : 0.0;
      split(w * bsdf * (-d.z()) / (p_m + p_b), bsdf, d);  // w·f·cos γ/p_m · p_m/(p_m + p_b)
    }
    if (!sample_bsdf) return;
    const LensScatter::Sample s = lens->sample(in, rng);
    if (s.valid) {
      const Eigen::Vector2d landing = receiver.landing_point_m(s.direction);
      if (receiver.mask().transmits(landing.x(), landing.y())) {
        const double f = lens->eval(in, s.direction, per_term.data());
        split(w * in.tis * s.pdf_sr / (s.pdf_sr + mask_pdf(s.direction)), f, s.direction);
      }
    }
  };

  double throughput = 1.0;
  int order = 0;
  int last_part = -1;
  bool counts_on_crossing = true;  // source and specular vertices score by crossing
  double prev_pdf = 0.0;           // solid-angle pdf of the last sampled direction (non-specular)
  Eigen::Vector3d prev_vertex = ray.origin_m;
  tally.energy.injected += 1.0;
  while (true) {
    const Hit hit = scene.intersect(ray);
    const Receiver::Crossing crossing = receiver.cross(ray.origin_m, ray.direction, hit.distance_m);
    if (crossing.through_aperture) {
      // Where the ray crosses the aperture plane z = 0 (it goes down there), for the recorder only.
      const Eigen::Vector3d at =
          c.recorder ? Eigen::Vector3d(ray.origin_m - ray.origin_m.z() / ray.direction.z() * ray.direction)
                     : Eigen::Vector3d::Zero();
      tally.energy.received += throughput;
      const double transmitted = lens ? throughput * lens->specular_transmittance(ray.direction) : throughput;
      if (crossing.detected) {
        if (counts_on_crossing || !c.nee) {
          add_specular(transmitted, order, last_part, ray.direction, at);
        } else if (c.mis) {
          // Balance heuristic against next-event estimation of the same direction.
          const double p_nee = receiver.connection_pdf(prev_vertex, ray.direction);
          add_specular(transmitted * prev_pdf / (prev_pdf + p_nee), order, last_part, ray.direction, at);
        }
      }
      if (lens && order < c.options.max_order) {
        // The lumped lens scatter; against next-event estimation onto the pupil disk.
        if (counts_on_crossing || !c.nee)
          score_pupil(throughput, order + 1, ray.direction, at);
        else if (c.mis)
          score_pupil(throughput * prev_pdf / (prev_pdf + receiver.disk_connection_pdf(prev_vertex, ray.direction)),
                      order + 1, ray.direction, at);
      }
      break;
    }
    if (!hit.valid()) {
      tally.energy.escaped += throughput;
      break;
    }
    if (order == c.options.max_order) {
      tally.energy.truncated += throughput;
      break;
    }
    ++order;
    last_part = hit.part;
    const ScatterModel& model = c.problem.materials[static_cast<std::size_t>(hit.part)];
    if (model.is_absorber()) {
      tally.energy.absorbed += throughput;
      break;
    }
    const Eigen::Vector3d p = ray.origin_m + hit.distance_m * ray.direction;
    const Eigen::Vector3d n = hit.normal.dot(ray.direction) < 0 ? hit.normal : Eigen::Vector3d(-hit.normal);
    const Frame frame = Frame::from_normal(n);
    const Eigen::Vector3d wi = frame.to_local(-ray.direction);
    if (c.recorder) c.recorder->vertex(p, hit.part);

    // A next-event connection from this vertex: the light it carries, f·cos·G, weighted against
    // BSDF sampling of the same direction (with MIS: p_nee/(p_nee + p_bsdf), p_nee = 1/G; bounded
    // even where G diverges, at wall points next to the aperture rim); none when invalid or blocked.
    auto connect = [&](const Receiver::Connection& link) -> std::optional<double> {
      if (!link.valid) return std::nullopt;
      const Eigen::Vector3d wo = frame.to_local(link.direction);
      const double f = wo.z() > 0 ? model.eval(wi, wo) : 0.0;
      if (!(f > 0)) return std::nullopt;
      Ray shadow;
      shadow.origin_m = scene.leave_surface(p, n, link.direction);
      shadow.direction = link.direction;
      shadow.tfar_m = link.distance_m - scene.offset_m();
      if (scene.occluded(shadow)) return std::nullopt;
      const double mis_weight = c.mis ? 1.0 / (1.0 + model.pdf(wi, wo) * link.factor) : 1.0;
      return throughput * f * wo.z() * link.factor * mis_weight;
    };
    // Next-event estimation towards the receiver ...
    if (c.nee && !model.is_specular()) {
      const Receiver::Connection link = receiver.sample_connection(p, rng);
      if (const std::optional<double> v = connect(link)) {
        const double t = lens ? lens->specular_transmittance(link.direction) : 1.0;
        add_specular(*v * t, order, hit.part, link.direction, p + link.distance_m * link.direction);
      }
    }
    // ... and onto the pupil of the lumped lens scatter (a uniform point of the aperture disk).
    if (lens && c.nee && !model.is_specular() && order < c.options.max_order) {
      const Receiver::Connection link = receiver.sample_disk_connection(p, rng);
      if (const std::optional<double> v = connect(link))
        score_pupil(*v, order + 1, link.direction, p + link.distance_m * link.direction);
    }

    // Continue by sampling the scatter model.
    const ScatterSample s = model.sample(wi, rng);
    if (!s.valid) {
      tally.energy.absorbed += throughput;
      break;
    }
    tally.energy.absorbed += throughput * (1.0 - s.weight);
    throughput *= s.weight;
    counts_on_crossing = s.specular;
    prev_pdf = s.pdf_sr;
    prev_vertex = p;
    if (c.nee && !c.mis && !s.specular && order == c.options.max_order) {
      // Nothing more can score: a crossing after a non-specular vertex is NEE's, the next hit is cut.
      tally.energy.truncated += throughput;
      break;
    }
    if (c.options.russian_roulette && throughput < c.options.roulette_threshold) {
      const double q = throughput / c.options.roulette_threshold;
      if (rng.uniform() >= q) {
        tally.energy.roulette -= throughput;
        break;
      }
      tally.energy.roulette += c.options.roulette_threshold - throughput;
      throughput = c.options.roulette_threshold;
    }
    const Eigen::Vector3d wo_world = frame.to_world(s.wo).normalized();
    ray.origin_m = scene.leave_surface(p, n, wo_world);
    ray.direction = wo_world;
    ray.tnear_m = 0.0;
  }
  tally.add_path(score);
}

namespace {

// The bounding cylinder of the scene (axis along z), for source disks that are cheap to build per
// path (MixtureSources below), unlike CollimatedSource's own constructor, which projects every
// mesh vertex.
using CylinderBounds = MixtureSource::Bounds;

// A source disk normal to s covering the cylinder. The cylinder is the hull of its two end disks;
// each projects into a circle of radius ρ about its projected centre, so the circle about the
// midpoint of the two projected centres with radius half their distance + ρ covers it.
CollimatedSource cylinder_disk_source(const Eigen::Vector3d& s, const CylinderBounds& b) {
  const Eigen::Vector3d a(b.cx, b.cy, b.zmin), c(b.cx, b.cy, b.zmax);
  const Eigen::Vector3d mid = 0.5 * (a + c);
  const Eigen::Vector3d half = 0.5 * (c - a);
  const double half_proj = (half - half.dot(s) * s).norm();
  const double radius_m = (half_proj + b.radius_m) * (1.0 + 1e-6);
  // Most upstream point of the cylinder along s: an end centre plus ρ·|s_⟂z|.
  const double h = std::max(a.dot(s), c.dot(s)) + b.radius_m * std::hypot(s.x(), s.y());
  const double margin = 1e-3 * std::max(radius_m, 1e-6);
  return CollimatedSource(s, mid - mid.dot(s) * s + (h + margin) * s, radius_m);
}

CylinderBounds cylinder_bounds(const Scene& scene, double exit_radius_m) {
  const auto& pts = scene.vertices_m();
  CylinderBounds b;
  double xmin = -exit_radius_m, xmax = exit_radius_m, ymin = -exit_radius_m, ymax = exit_radius_m;
  b.zmin = 0.0;  // the exit disk lies in z = 0
  b.zmax = 0.0;
  for (const auto& p : pts) {
    xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    b.zmin = std::min(b.zmin, p.z()), b.zmax = std::max(b.zmax, p.z());
  }
  b.cx = 0.5 * (xmin + xmax);
  b.cy = 0.5 * (ymin + ymax);
  b.radius_m = std::hypot(b.cx, b.cy) + exit_radius_m;
  for (const auto& p : pts) b.radius_m = std::max(b.radius_m, std::hypot(p.x() - b.cx, p.y() - b.cy));
  return b;
}

}  // namespace

void trace_forward_paths(const PstProblem& problem, const CollimatedSource& source, std::uint64_t stream,
                         std::uint64_t first_path, std::uint64_t last_path, const PstOptions& options,
                         Tally& tally, const ForwardScoreHook* hook) {
  const PathContext context{problem, options, true, options.multiple_importance,
                            source.disk_area_m2() / problem.receiver.averaging_area_m2(), hook};
  throw_if_stopped();  // callers pass one block at a time
  for (std::uint64_t path = first_path; path < last_path; ++path) {
    Rng rng(options.seed, stream, path);
    trace_path(context, source.sample(rng), rng, tally);
  }
}

MixtureSource::MixtureSource(const PstProblem& problem, std::span<const SourceDirection> directions,
                             std::span<const double> weights) {
  STRAY_CHECK(problem.scene != nullptr);
  STRAY_CHECK(!directions.empty() && directions.size() == weights.size());
  // CDF table of the weights (prefix sums in index order, normalised).
  cdf_.resize(weights.size());
  for (std::size_t k = 0; k < weights.size(); ++k) {
    STRAY_CHECK(std::isfinite(weights[k]) && weights[k] >= 0.0);
    total_ += weights[k];
    cdf_[k] = total_;
  }
  STRAY_CHECK(total_ > 0.0);
  for (double& c : cdf_) c /= total_;
  towards_.resize(directions.size());
  for (std::size_t k = 0; k < directions.size(); ++k) towards_[k] = directions[k].towards_source();
  bounds_ = cylinder_bounds(*problem.scene, problem.receiver.aperture_radius_m());
}

CollimatedSource MixtureSource::pick(Rng& rng) const {
  const double u = rng.uniform();
  const std::size_t k = std::min<std::size_t>(
      static_cast<std::size_t>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin()), cdf_.size() - 1);
  return cylinder_disk_source(towards_[k], bounds_);
}

void trace_forward_mixture_paths(const PstProblem& problem, const MixtureSource& source, std::uint64_t first_path,
                                 std::uint64_t last_path, const PstOptions& options, Tally& tally,
                                 const ForwardScoreHook* hook) {
  throw_if_stopped();  // callers pass one block at a time
  for (std::uint64_t path = first_path; path < last_path; ++path) {
    Rng rng(options.seed, kMixtureStream, path);
    const CollimatedSource disk = source.pick(rng);
    const PathContext context{problem, options, true, options.multiple_importance,
                              source.total_weight() * disk.disk_area_m2() / problem.receiver.averaging_area_m2(), hook};
    trace_path(context, disk.sample(rng), rng, tally);
  }
}

PstPoint estimate_forward_mixture(const PstProblem& problem, std::span<const SourceDirection> directions,
                                  std::span<const double> weights, const PstOptions& options) {
  STRAY_CHECK(problem.scene != nullptr);
  STRAY_CHECK(problem.materials.size() == problem.scene->part_count());
  STRAY_CHECK(options.max_order >= 0);
  const MixtureSource source(problem, directions, weights);
  const std::uint64_t n_paths = options.paths_per_angle;
  Tally sum(options.max_order, problem.tally_part_count());
  BlockRun run;
  run.n_blocks = (n_paths + kPathsPerBlock - 1) / kPathsPerBlock;
  run.progress = options.progress;
  run.trace = [&](std::uint64_t block, std::size_t, std::span<Tally> tally) {
    const std::uint64_t first = block * kPathsPerBlock, last = std::min(n_paths, first + kPathsPerBlock);
    trace_forward_mixture_paths(problem, source, first, last, options, tally[0], nullptr);
  };
  run_blocks(run, std::span<Tally>(&sum, 1));
  return finalize(sum, 0.0, 0.0, problem.tally_part_names());
}

ForwardBlocks::ForwardBlocks(const PstProblem& problem, std::span<const SourceDirection> directions,
                             const PstOptions& options, bool next_event_estimation)
    : problem_(problem), options_(options), nee_(next_event_estimation) {
  STRAY_CHECK(problem.scene != nullptr);
  STRAY_CHECK(problem.materials.size() == problem.scene->part_count());
  STRAY_CHECK(options.max_order >= 0);
  sources_.reserve(directions.size());
  for (const auto& d : directions)
    sources_.emplace_back(d, problem.scene->vertices_m(), problem.receiver.aperture_radius_m());
}

void ForwardBlocks::trace(std::size_t angle, std::uint64_t block, Tally& tally, PathRecorder* recorder) const {
  const CollimatedSource& source = sources_[angle];
  PathContext context{problem_, options_, nee_, nee_ && options_.multiple_importance,
                      source.disk_area_m2() / problem_.receiver.averaging_area_m2()};
  context.recorder = recorder;
  const std::uint64_t first = block * kPathsPerBlock;
  const std::uint64_t last = std::min(options_.paths_per_angle, first + kPathsPerBlock);
  for (std::uint64_t path = first; path < last; ++path) {
    Rng rng(options_.seed, angle, path);
    const Ray start = source.sample(rng);
    if (recorder) recorder->start(path, start.origin_m);
    trace_path(context, start, rng, tally);
  }
}

bool relative_error_reached(std::span<const PstPoint> points, double target) {
  return std::all_of(points.begin(), points.end(),
                     [&](const PstPoint& p) { return p.pst.std_error <= target * p.pst.mean; });
}

PstCurve estimate_forward(const PstProblem& problem, std::span<const SourceDirection> directions,
                          const PstOptions& options, bool next_event_estimation) {
  const ForwardBlocks tracer(problem, directions, options, next_event_estimation);
  const std::size_t n_dirs = directions.size();
  auto finish = [&](std::span<const Tally> totals) {
    std::vector<PstPoint> points;
    for (std::size_t angle = 0; angle < n_dirs; ++angle)
      points.push_back(finalize(totals[angle], rad_to_deg(directions[angle].theta_rad),
                                rad_to_deg(directions[angle].psi_rad), problem.tally_part_names()));
    return points;
  };
  std::vector<Tally> totals(n_dirs, Tally(options.max_order, problem.tally_part_count()));
  BlockRun run;
  run.n_blocks = (options.paths_per_angle + kPathsPerBlock - 1) / kPathsPerBlock;
  run.slots = n_dirs;
  run.task_per_slot = true;
  run.progress = options.progress;
  run.trace = [&](std::uint64_t block, std::size_t angle, std::span<Tally> tally) { tracer.trace(angle, block, tally[0]); };
  if (options.target_rel_err > 0)
    run.enough = [&](std::span<const Tally> t, std::uint64_t) { return relative_error_reached(finish(t), options.target_rel_err); };
  const std::uint64_t blocks = n_dirs ? run_blocks(run, totals) : 0;

  PstCurve curve;
  curve.receiver = problem.receiver.name();
  curve.method = next_event_estimation ? "forward" : "forward-analog";
  curve.paths_per_angle = std::min(options.paths_per_angle, blocks * kPathsPerBlock);
  curve.points = finish(totals);
  curve.target_rel_err = options.target_rel_err;
  curve.target_reached = options.target_rel_err > 0 && relative_error_reached(curve.points, options.target_rel_err);
  return curve;
}

const char* method_name(PstMethod m) {
  switch (m) {
    case PstMethod::forward: return "forward";
    case PstMethod::forward_analog: return "forward-analog";
    case PstMethod::adjoint: return "adjoint";
    case PstMethod::adjoint_binned: return "adjoint-binned";
  }
  return "?";
}

PstCurve compute_pst(const PstProblem& problem, std::span<const SourceDirection> directions, PstMethod method,
                     const PstOptions& options) {
  switch (method) {
    case PstMethod::forward: return estimate_forward(problem, directions, options, true);
    case PstMethod::forward_analog: return estimate_forward(problem, directions, options, false);
    case PstMethod::adjoint: return estimate_adjoint(problem, directions, options);
    case PstMethod::adjoint_binned: return estimate_adjoint_binned(problem, directions, options);
  }
  STRAY_CHECK(false);
  return {};
}

}  // namespace stray::raytrace
