#include "raytrace/adjoint_estimator.h"

#include <algorithm>
#include <atomic>
#include <optional>
#include <cmath>
#include <span>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/units.h"
#include "core/work_share.h"
#include "raytrace/forward_path.h"
#include "raytrace/scatter_frame.h"
#include "raytrace/simple_scatter.h"
#include "raytrace/block_runner.h"
#include "raytrace/direction_bins.h"
#include "raytrace/direction_fans.h"
#include "raytrace/escape_sampler.h"
#include "raytrace/exit_direct.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/sky_predictor.h"

namespace stray::raytrace {
namespace {

constexpr std::uint64_t kAdjointStream = 0xad701a7ULL;  // stream id apart from the forward angle indices
constexpr double kPupilScatterChance = 0.5;  // lumped lens scatter: probability of the scattered branch
constexpr std::uint64_t kExitDirectStream = 0xd1ec7e1ULL;  // the exit-side direct part
constexpr std::uint64_t kSideShadowStream = 0x51de5ULL;      // the roulette of shadow rays predicted blocked
constexpr double kSideShadowChance = 1.0 / 64;  // the chance of tracing a shadow ray predicted blocked
constexpr std::uint64_t kDirectStride = 8, kDirectMinSamples = 512;  // the exit-side direct part's share of paths
// Binned: escape directions sampled per vertex deeper than kNearTop cap radii below the cap (the
// shallower vertices evaluate each direction: they see much of the sky, docs/model.md §1.11).
constexpr int kEscapeSamples = 32;
constexpr double kNearTop = 1.0;

struct Start {
  Ray ray;
  double weight = 0.0;
};

Start start_on_receiver(const PstProblem& problem, Rng& rng) {
  const Receiver& receiver = problem.receiver;
  Start s;
  if (receiver.traced()) {
    // A uniform point of the mask on the detector, a cosine-weighted direction up into the lens:
    // PST = π·(1 − R_det)·E[L/E_in] (the detector absorbs 1 − R_det of what reaches it).
    const OpticalSurface& detector = *problem.scene->optical(static_cast<int>(problem.scene->part_count()) - 1);
    STRAY_CHECK(detector.kind == OpticalSurface::Kind::detector);
    const Eigen::Vector2d m = receiver.mask().sample_uniform(rng.uniform(), rng.uniform());
    s.ray = Ray{Eigen::Vector3d(m.x(), m.y(), detector.vertex_z_m),
                LambertianScatter::cosine_hemisphere(rng.uniform(), rng.uniform()), kOpticalTnearM};
    // No detector beyond its disk (study::fit_lens_to_mask makes the mask fit inside it).
    s.weight = m.norm() <= detector.radius_m ? kPi * (1.0 - detector.reflectance.value_or(0.0)) : 0.0;
    return s;
  }
  const double radius = receiver.aperture_radius_m();
  const double r = radius * std::sqrt(rng.uniform());
  const double phi = 2 * kPi * rng.uniform();
  s.ray.origin_m = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0.0);
  if (receiver.kind() == Receiver::Kind::exit) {
    s.ray.direction = LambertianScatter::cosine_hemisphere(rng.uniform(), rng.uniform());
    s.weight = kPi;
  } else {
    const double f = receiver.focal_length_m();
    const Eigen::Vector2d m = receiver.mask().sample_uniform(rng.uniform(), rng.uniform());
    const Eigen::Vector3d d = Eigen::Vector3d(m.x(), m.y(), -f).normalized();  // light's direction
    s.ray.direction = -d;
    const double cos_g = -d.z();
    s.weight = kPi * radius * radius * std::pow(cos_g, 4) / (f * f);
  }
  return s;
}

// One adjoint path's scattered scores by direction. Only the directions it scored are folded into
// their (per-block, zeroed) tallies when it ends; the block then adds the others as empty paths
// (the same sums: a zero score adds nothing but the path count), so a path costs its scores, not
// the grid size.
class PathScores {
 public:
  explicit PathScores(std::size_t n) : value_(n, 0.0), scored_(n, 0) {}
  void add(std::size_t j, double v) {
    if (!scored_[j]) {
      scored_[j] = 1;
      touched_.push_back(j);
    }
    value_[j] += v;
  }
  void end_path(std::span<Tally> tallies) {
    for (std::size_t j : touched_) {
      tallies[j].add_path(PathScore{0.0, value_[j]});
      value_[j] = 0.0;
      scored_[j] = 0;
    }
    touched_.clear();
  }
  // The block's tallies hold exactly its scored paths so far.
  void end_block(std::span<Tally> tallies, std::uint64_t block_paths) {
    for (Tally& t : tallies) t.add_empty_paths(block_paths - t.paths);
  }

 private:
  std::vector<double> value_;
  std::vector<std::uint8_t> scored_;
  std::vector<std::size_t> touched_;
};

// The adjoint's scattered estimate `point` combined with the forward pass's direct part `d`.
PstPoint combine_parts(PstPoint point, const PstPoint& d) {
    // Combine with the forward direct part (independent estimates: variances add).
    point.direct = d.direct;
    const Estimate adjoint_scattered = point.scattered;
    point.scattered.mean += d.scattered.mean;  // zero but through a traced lens
    point.scattered.std_error = std::hypot(point.scattered.std_error, d.scattered.std_error);
    point.by_order[0] = d.direct.mean;
    for (std::size_t k = 1; k < point.by_order.size() && k < d.by_order.size(); ++k) point.by_order[k] += d.by_order[k];
    for (std::size_t k = 0; k < point.by_part.size(); ++k) point.by_part[k].second += d.by_part[k].second;
    for (std::size_t k = 0; k < point.by_mechanism.size(); ++k) point.by_mechanism[k] += d.by_mechanism[k];
    // The forward pass's direct and scattered parts come from the same paths (correlated): its
    // total's error, then the independent adjoint part.
    point.pst.mean = d.pst.mean + adjoint_scattered.mean;
    point.pst.std_error = std::hypot(d.pst.std_error, adjoint_scattered.std_error);
    point.energy = d.energy;
    point.truncated_fraction = 0.0;
    return point;
}


// The binned method's bin widths (θ, ψ): the options', or their defaults (raytrace/pst_problem.h).
std::pair<double, double> bin_widths(std::span<const SourceDirection> directions, const Receiver& receiver,
                                     const PstOptions& options) {
  double theta = options.bin_theta_rad;
  if (theta <= 0) {
    std::vector<double> t;
    for (const SourceDirection& d : directions) t.push_back(d.theta_rad);
    std::sort(t.begin(), t.end());
    theta = deg_to_rad(0.5);
    for (std::size_t i = 1; i < t.size(); ++i)
      if (t[i] - t[i - 1] > 1e-12 && t[i] - t[i - 1] < theta * (1 - 1e-9)) theta = t[i] - t[i - 1];
  }
  double psi = options.bin_psi_rad;
  if (psi <= 0) {
    const bool round_mask = receiver.kind() == Receiver::Kind::exit ||
                            receiver.mask().kind() == geometry::FocalMask::Kind::disk;
    if (!round_mask)
      throw_input_error("method adjoint-binned: the {} receiver's mask is not axially symmetric; give the azimuth bin "
                        "width (--bin-psi-deg, pst.bin_psi_deg)", receiver.name());
    psi = 2 * kPi;
  }
  return {theta, psi};
}

PstCurve estimate(const PstProblem& problem, std::span<const SourceDirection> directions, const PstOptions& options,
                  bool binned) {
  STRAY_CHECK(problem.scene != nullptr);
  const Scene& scene = *problem.scene;
  const Receiver& receiver = problem.receiver;
  const bool traced = receiver.traced();
  const LensScatter* lens = receiver.lens_scatter();
  const std::size_t parts = problem.tally_part_count();
  const std::size_t n_dirs = directions.size();
  const std::uint64_t n_paths = options.paths_per_angle;
  const std::uint64_t n_blocks = (n_paths + kPathsPerBlock - 1) / kPathsPerBlock;

  std::vector<Eigen::Vector3d> towards(n_dirs);
  for (std::size_t j = 0; j < n_dirs; ++j) towards[j] = directions[j].towards_source();

  // The binned method: escape directions through the entrance cap, scored into the directions'
  // bins; at the exit receiver its direct part from the exit side.
  std::optional<DirectionBins> bins;
  std::optional<EscapeSampler> escape;
  std::optional<ExitDirect> exit_direct;
  const std::pair<double, double> widths = binned ? bin_widths(directions, receiver, options) : std::pair{0.0, 0.0};
  const double bin_theta = widths.first, bin_psi = widths.second;
  // Shadow rays predicted blocked (they miss the entrance cap, or cross an opaque ring of the
  // baffle: raytrace/sky_predictor.h) are traced with probability kSideShadowChance (weight
  // 1/chance): unbiased for any mesh, and where the prediction is right (every generated baffle)
  // it saves those rays at no cost in variance.
  const EntranceCap cap = find_entrance_cap(scene);
  const SkyPredictor sky = SkyPredictor::scan(scene, cap);
  const DirectionFans fans(directions);
  if (binned) {
    bins.emplace(directions, bin_theta, bin_psi);
    escape.emplace(cap);
  }
  // At the exit receiver the direct part comes from the exit side, for each exact direction
  // (raytrace/exit_direct.h): a point of the exit disk and one shadow ray, where a forward pass
  // traced a source ray per direction, most of which end on the baffle (beyond the geometric
  // cut-off all of them) — that pass cost the plain adjoint about two thirds of its time.
  std::vector<ExitDirect::Direction> exit_directions;
  // Its samples: a path in kDirectStride for each direction (with enough paths): the direct part
  // is smooth and needs far fewer samples than the scattered part for the same error.
  const std::uint64_t direct_stride = n_paths >= kDirectStride * kDirectMinSamples ? kDirectStride : 1;
  if (receiver.kind() == Receiver::Kind::exit) {
    exit_direct.emplace(scene, receiver.aperture_radius_m(), sky);
    for (const Eigen::Vector3d& s : towards) exit_directions.push_back(exit_direct->prepare(s));
  }

  // Direct light (order 0): forward paths cut at the first surface.
  // Through a traced lens the forward pass also takes every path whose first scatter is reached
  // through the optics (refracted or reflected on the way: a shadow ray from such a vertex meets a
  // lens surface, so the adjoint cannot connect it), with next-event estimation; paths whose first
  // scatter is lit directly are left to the adjoint. The two sets are disjoint and complete. A lens
  // with surface scatter: the forward pass also takes every path that scatters at a lens surface
  // (such a vertex is seen by no shadow ray either), following directly lit light for it, and the
  // adjoint's chains pass only the surfaces' specular fractions (raytrace/lens_path.cpp).
  PstOptions direct_options = options;
  direct_options.progress = nullptr;
  if (receiver.traced()) {
    direct_options.first_scatter_through_optics_only = true;
  } else {
    direct_options.max_order = 0;
  }
  std::optional<ForwardBlocks> direct;
  if (!exit_direct) direct.emplace(problem, directions, direct_options, receiver.traced());

  // Every block: the forward pass's paths of that block for every direction (slots [0, n_dirs)),
  // then the adjoint paths of that block (slots [n_dirs, 2 n_dirs)), scheduled by
  // raytrace/block_runner.h (chunks merged in block order: bit-identical for any thread or rank
  // count, memory bounded by a chunk).
  // Every slot has the adjoint's shape: one flat layout for the sum over MPI ranks (the forward
  // pass leaves the orders above its own max_order at zero).
  std::vector<Tally> totals(2 * n_dirs, Tally(options.max_order, parts));
  BlockRun run;
  run.n_blocks = n_blocks;
  run.slots = 2 * n_dirs;
  run.progress = options.progress;
  run.trace = [&](std::uint64_t block, std::size_t, std::span<Tally> slot_tallies) {
    const std::uint64_t first = block * kPathsPerBlock, last = std::min(n_paths, first + kPathsPerBlock);
    if (direct) {
      for (std::size_t j = 0; j < n_dirs; ++j) direct->trace(j, block, slot_tallies[j]);
    } else {
      // Each direction's direct part takes every direct_stride-th path (its own stratum of
      // independent paths, so its tally's mean and error are those of that many samples). A
      // sample that cannot score (no lens and no roulette ray) draws nothing and counts as an
      // empty path.
      std::vector<std::uint64_t> empty(n_dirs, 0);
      for (std::uint64_t path = first; path < last; ++path) {
        Rng rng(options.seed, kExitDirectStream, path);
        const double miss_weight = side_miss_weight(kSideShadowChance, rng);
        for (std::size_t j = (direct_stride - path % direct_stride) % direct_stride; j < n_dirs; j += direct_stride) {
          const double v = exit_directions[j].lens_chance > 0 || miss_weight > 0
                               ? exit_direct->sample(exit_directions[j], miss_weight, rng) : 0.0;
          if (v == 0) {
            ++empty[j];
            continue;
          }
          slot_tallies[j].by_order[0] += v;
          slot_tallies[j].by_mechanism[static_cast<std::size_t>(Mechanism::direct)] += v;
          slot_tallies[j].add_path(PathScore{v, 0.0});
        }
      }
      for (std::size_t j = 0; j < n_dirs; ++j) slot_tallies[j].add_empty_paths(empty[j]);
    }
    std::span<Tally> tallies = slot_tallies.subspan(n_dirs, n_dirs);
    {
      PathScores scores(n_dirs);
      for (std::uint64_t path = first; path < last; ++path) {
        Rng rng(options.seed, kAdjointStream, path);
        Rng side_rng(options.seed, kSideShadowStream, path);  // apart, so the paths are those of any cap
        // The weight of the shadow ray from x towards s: 1 when predicted to reach the sky, else
        // that of the vertex's one roulette draw (1/chance or 0: not traced).
        double miss_weight = 0.0;
        auto shadow_weight = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& s) {
          return sky.shadow_weight(x, s, miss_weight);
        };
        Start start = start_on_receiver(problem, rng);
        Ray ray = start.ray;
        double throughput = 1.0;
        int first_part = -1;
        bool reflected = false, optics_scatter = false;
        int pupil_events = 0;  // 1 when the path scattered at the lumped lens scatter's pupil
        if (lens) {
          // The pupil is the adjoint path's first vertex: light of the source directions that reaches
          // it unobstructed is scattered towards the start direction (order 1) ...
          const Eigen::Vector3d d_out = -ray.direction;  // the light's direction into the lens
          std::array<double, LensScatter::kMaxTerms> per_term{};
          auto score_pupil = [&](std::size_t j, double v) {
            scores.add(j, v);
            tallies[j].by_order[1] += v;
            tallies[j].by_mechanism[static_cast<std::size_t>(Mechanism::optics_scatter)] += v;
            for (std::size_t i = 0; i < lens->term_count(); ++i) tallies[j].by_part[problem.lens_scatter_part(i)] += v * per_term[i];
          };
          for (int m = 0; binned && m < kEscapeSamples && options.max_order >= 1; ++m) {
            const EscapeSampler::Sample e = escape->sample(ray.origin_m, Eigen::Vector3d::UnitZ(), rng);
            if (!e.valid || e.direction.z() <= 0) continue;
            const double f = lens->eval(lens->incident(-e.direction), d_out, per_term.data());
            if (!(f > 0)) continue;
            if (scene.occluded(Ray{ray.origin_m, e.direction})) continue;
            const double v = start.weight * f * e.direction.z() / (kEscapeSamples * e.pdf_sr);
            for (std::size_t i = 0; i < lens->term_count(); ++i) per_term[i] /= f;
            bins->for_each_bin(e.direction, [&](std::size_t j, double inv_omega) { score_pupil(j, v * inv_omega); });
          }
          miss_weight = side_miss_weight(kSideShadowChance, side_rng);
          for (std::size_t j = 0; !binned && j < n_dirs && options.max_order >= 1; ++j) {
            const double cos_in = towards[j].z();
            if (cos_in <= 0) continue;
            const double f = lens->eval(lens->incident(-towards[j]), d_out, per_term.data());
            if (!(f > 0)) continue;
            const double w = shadow_weight(ray.origin_m, towards[j]);
            if (w == 0 || scene.occluded(Ray{ray.origin_m, towards[j]})) continue;
            const double v = start.weight * f * cos_in * w;
            scores.add(j, v);
            tallies[j].by_order[1] += v;
            tallies[j].by_mechanism[static_cast<std::size_t>(Mechanism::optics_scatter)] += v;
            for (std::size_t i = 0; i < lens->term_count(); ++i)
              tallies[j].by_part[problem.lens_scatter_part(i)] += v * per_term[i] / f;
          }
          // ... then the path goes on either unscattered (the specular transmittance) or from an
          // incoming direction sampled from the scatter (raytrace/lens_scatter.h), half and half.
          const bool can_scatter = options.max_order >= 2;
          if (can_scatter && rng.uniform() < kPupilScatterChance) {
            const LensScatter::Incoming in = lens->sample_incoming(d_out, rng);
            if (!in.valid) {
              scores.end_path(tallies);
              continue;
            }
            throughput *= in.weight / kPupilScatterChance;
            ray.direction = -in.d_in;
            pupil_events = 1;
            first_part = static_cast<int>(problem.lens_scatter_part(in.term));
            optics_scatter = true;
          } else {
            throughput *= lens->specular_transmittance(d_out) / (can_scatter ? 1.0 - kPupilScatterChance : 1.0);
          }
        }
        for (int order = 1 + pupil_events; order <= options.max_order; ++order) {
          Hit hit;
          if (traced) {
            // Through the lens's specular chain (refraction, Fresnel, detector reflection).
            // Surfaces with scatter pass their specular fraction: light that scatters at a lens
            // surface is the forward pass's (below).
            const ChainEnd end = follow_optics(problem, ray, rng, reflected, true);
            if (end.kind != ChainEnd::Kind::mesh) break;
            throughput *= end.weight;
            hit = end.hit;
          } else {
            hit = scene.intersect(ray);
            if (!hit.valid()) break;
            if (order > 1 && receiver.cross(ray.origin_m, ray.direction, hit.distance_m).through_aperture) break;
          }
          const ScatterModel& model = problem.materials[static_cast<std::size_t>(hit.part)];
          if (model.is_absorber()) break;
          if (first_part < 0) first_part = hit.part;
          optics_scatter = optics_scatter || static_cast<std::size_t>(hit.part) >= problem.first_lens_part;
          const std::size_t mechanism = static_cast<std::size_t>(
              optics_scatter ? Mechanism::optics_scatter : reflected ? Mechanism::ghost : Mechanism::baffle);
          const Eigen::Vector3d p = ray.origin_m + hit.distance_m * ray.direction;
          const Eigen::Vector3d n = hit.normal.dot(ray.direction) < 0 ? hit.normal : Eigen::Vector3d(-hit.normal);
          const Frame frame = Frame::from_normal(n);
          const Eigen::Vector3d wo = frame.to_local(-ray.direction);  // physical light leaves towards the previous vertex
          auto score = [&](std::size_t j, double v) {
            scores.add(j, v);
            tallies[j].by_order[static_cast<std::size_t>(order)] += v;
            tallies[j].by_part[static_cast<std::size_t>(first_part)] += v;
            tallies[j].by_mechanism[mechanism] += v;
          };
          // The binned method samples escape directions only from vertices deep in the baffle (a
          // small sky, reached by few fixed directions); near the top, one shadow ray per bin
          // (most of them see the sky there).
          const bool sample_escape = binned && escape->cap().z_m - p.z() > kNearTop * escape->cap().radius_m;
          for (int m = 0; sample_escape && !model.is_specular() && m < kEscapeSamples; ++m) {
            const EscapeSampler::Sample e = escape->sample(p, n, rng);
            if (!e.valid) continue;
            const double cos_s = e.direction.dot(n);
            if (cos_s <= 0) continue;
            const double f = model.eval(frame.to_local(e.direction), wo);
            if (f <= 0) continue;
            if (scene.occluded(Ray{scene.leave_surface(p, n, e.direction), e.direction})) continue;
            const double v = start.weight * throughput * f * cos_s / (kEscapeSamples * e.pdf_sr);
            bins->for_each_bin(e.direction, [&](std::size_t j, double inv_omega) { score(j, v * inv_omega); });
          }
          if (!sample_escape && !model.is_specular()) {
            miss_weight = side_miss_weight(kSideShadowChance, side_rng);
            auto visit = [&](std::size_t j, const Eigen::Vector3d& sj) {
              const double cos_s = sj.dot(n);
              if (cos_s <= 0) return;
              const double w = shadow_weight(p, sj);  // the cheapest test that ends most directions
              if (w == 0) return;
              const double f = model.eval(frame.to_local(sj), wo);
              if (f <= 0) return;
              Ray shadow{scene.leave_surface(p, n, sj), sj};
              if (scene.occluded(shadow)) return;
              score(j, start.weight * throughput * f * cos_s * w);
            };
            if (binned) {
              // A direction uniform in each bin (its expectation is the bin's average, as for the
              // escape samples).
              for (std::size_t j = 0; j < n_dirs; ++j) visit(j, bins->sample(j, rng.uniform(), rng.uniform()));
            } else {
              // Only the directions through the cap, unless this vertex's roulette traces the rays
              // predicted blocked (then every direction).
              fans.for_each(p, cap, miss_weight > 0, [&](std::size_t j) { visit(j, towards[j]); });
            }
          }
          const ScatterSample s = model.sample(wo, rng);
          if (!s.valid) break;
          throughput *= s.weight;
          if (options.russian_roulette && throughput < options.roulette_threshold) {
            if (rng.uniform() >= throughput / options.roulette_threshold) break;
            throughput = options.roulette_threshold;
          }
          const Eigen::Vector3d d = frame.to_world(s.wo).normalized();
          ray = Ray{scene.leave_surface(p, n, d), d};
        }
        scores.end_path(tallies);
      }
      scores.end_block(tallies, last - first);
    }
  };
  auto finish = [&](std::span<const Tally> t) {
    std::vector<PstPoint> points;
    for (std::size_t j = 0; j < n_dirs; ++j)
      points.push_back(combine_parts(finalize(t[n_dirs + j], rad_to_deg(directions[j].theta_rad),
                                              rad_to_deg(directions[j].psi_rad), problem.tally_part_names()),
                                     finalize(t[j], rad_to_deg(directions[j].theta_rad),
                                              rad_to_deg(directions[j].psi_rad), problem.tally_part_names())));
    return points;
  };
  if (options.target_rel_err > 0)
    run.enough = [&](std::span<const Tally> t, std::uint64_t) { return relative_error_reached(finish(t), options.target_rel_err); };
  const std::uint64_t blocks = n_dirs ? run_blocks(run, totals) : 0;

  PstCurve curve;
  curve.receiver = receiver.name();
  curve.method = binned ? "adjoint-binned" : "adjoint";
  curve.bin_theta_rad = bin_theta;
  curve.bin_psi_rad = bin_psi;
  curve.paths_per_angle = std::min(n_paths, blocks * kPathsPerBlock);
  curve.points = finish(totals);
  curve.target_rel_err = options.target_rel_err;
  curve.target_reached = options.target_rel_err > 0 && relative_error_reached(curve.points, options.target_rel_err);
  return curve;
}

}  // namespace

PstCurve estimate_adjoint(const PstProblem& problem, std::span<const SourceDirection> directions,
                          const PstOptions& options) {
  return estimate(problem, directions, options, false);
}

PstCurve estimate_adjoint_binned(const PstProblem& problem, std::span<const SourceDirection> directions,
                                 const PstOptions& options) {
  return estimate(problem, directions, options, true);
}

}  // namespace stray::raytrace
