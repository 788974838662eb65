// Forward paths through a traced lens (raytrace/traced_lens.h, docs/model.md §5).
//
// A path is a sequence of specular chains (refractions and reflections at optical surfaces and at
// the detector, raytrace/dielectric_interface.h; no weight change: the Fresnel choice is a roulette,
// but for the ghost splitting of direct light below)
// joined at mesh vertices (baffle and lens mechanical parts) where the scatter models act as in the
// ideal-lens path, and at scatters on the lens's own surfaces (raytrace/surface_scatter.h: aimed
// next-event estimation at every crossing, a roulette for the continuation; see follow_chain and
// surface_mis below). A chain that the detector absorbs inside the mask scores the path's throughput.
// Next-event estimation at a non-specular vertex aims at a point of the lens's first surface (uniform
// over its projected clear disk, met from the object side) and follows that connection's own
// specular chain through the lens; it scores when that chain is absorbed inside the mask. A
// BSDF-sampled chain whose first segment meets the first surface is the same light: the two share
// it by the balance heuristic (MIS), or, NEE only, the BSDF chain does not score. A vertex inside the
// lens (below the top of its first surface: barrel, mounts, edges) also connects to a uniform point
// of the mask on the detector (a shadow ray; the detector absorbs 1 − R_det of it), shared in the
// same way with a BSDF segment that ends on the detector. Chains that start with neither (through
// a lens element, or via a baffle mirror) are not sampled by NEE and score in full.
//
// Ghost splitting (PstOptions::max_ghost_order = K). A ghost of direct light takes two or more
// reflections of a few percent each, so a roulette samples it in ~R² of the paths. Instead, while a
// path has not scattered (order 0) and has taken fewer than K partial reflections, every partial
// reflection (0 < R < 1: uncoated Fresnel, a coating's R, the detector's R_det for light travelling
// down) is split deterministically: the path goes on transmitted (at the detector: absorbed) with
// throughput·(1 − R), and a reflected branch with throughput·R and one reflection more is traced
// too, as a full path state (it may scatter, connect by NEE, be rouletted); total internal
// reflection (R = 1) does not split and does not count. Beyond K reflections, after a scatter, and
// on every NEE connection's chain the roulette acts as before. Branches wait on an explicit stack
// and are traced last in first out, drawing from the path's own Rng: the result depends on the
// path index alone. Each branch books its own throughput in the energy ledger (a split conserves
// it exactly), and the path's score is the sum over its branches (one add_path per source path).
// K = 0 is the pure roulette.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "core/units.h"
#include "raytrace/dielectric_interface.h"
#include "raytrace/forward_path.h"
#include "raytrace/lens_links.h"
#include "raytrace/scatter_frame.h"

namespace stray::raytrace {

namespace {

// The specular chain of follow_optics, resumable and optionally split. `end` holds the chain's
// progress (events so far, its first segment's record; a default ChainEnd starts a new chain) and
// receives its end. With `split` false every event is a roulette (as follow_optics documents). With
// `split` true a partial reflection (0 < R < 1: Fresnel, coating, or the detector's R_det for light
// travelling down) draws nothing: the chain goes on with the transmitted (detector: absorbed) part,
// `throughput` × (1 − R), and `branch(reflected_ray, throughput·R, progress)` is told of the
// reflected part (progress: the chain's record after this event). R = 1 (total internal reflection,
// a fully reflecting coating or detector) reflects and R = 0 transmits, both without a draw.
//
// Surface scatter (raytrace/surface_scatter.h), on the side (transmitted or reflected) each part
// leaves on. `hooks` null: the side's throughput × its specular fraction. Otherwise
// `hooks->aim(side, part, point, throughput, progress)` makes the next-event estimate of the side's
// scatter first (progress: the chain's record so far); then, with `roulette` (trace_lens_path's own
// chains), with probability TIS the light scatters (the chain ends as Kind::surface_scatter; a
// reflected part split off is handed to `branch` with a progress of that kind), else it goes on with
// throughput × specular/(1 − TIS), the rest booked in `absorbed`: power is conserved path by path.
// Without `roulette` (a next-event connection) it goes on with its specular fraction.
struct ChainHooks {
  std::function<void(const ScatterSide&, int part, const Eigen::Vector3d& point, double throughput, const ChainEnd& progress)> aim;
  bool roulette = true;
};

template <class Branch>
void follow_chain(const PstProblem& problem, Ray& ray, Rng& rng, bool& reflected, ChainEnd& end, bool split,
                  double& throughput, Branch&& branch, const ChainHooks* hooks = nullptr, double* absorbed = nullptr,
                  bool adjoint = false) {
  const Scene& scene = *problem.scene;
  const Receiver& receiver = problem.receiver;
  // The scatter of `surface` on the side leaving along d_out with throughput t; true: it scattered
  // (`side` filled).
  auto scatter = [&](const OpticalSurface& surface, int part, const Eigen::Vector3d& p, const Eigen::Vector3d& d_in,
                     const Eigen::Vector3d& d_out, bool side_reflected, double& t, ScatterSide& side) {
    if (!surface.scatter) return false;
    side = adjoint ? scatter_side(surface, p, -d_out, -d_in, side_reflected)
                   : scatter_side(surface, p, d_in, d_out, side_reflected);
    if (hooks) hooks->aim(side, part, p, t, end);
    if (!hooks || !hooks->roulette) {
      t *= side.specular;
      return false;
    }
    const double tis = side.in.tis;
    if (rng.uniform() < tis) return true;
    const double keep = tis < 1.0 ? side.specular / (1.0 - tis) : 0.0;
    if (absorbed) *absorbed += t * (1.0 - keep);
    t *= keep;
    return false;
  };
  auto end_scattered = [&](const Hit& hit, const Eigen::Vector3d& p, const ScatterSide& side) {
    ++end.events;
    end.kind = ChainEnd::Kind::surface_scatter;
    end.hit = hit;
    end.point = p;
    end.side = side;
  };
  for (;; ++end.events) {
    const int events = end.events;
    const Hit hit = scene.intersect(ray);
    if (events == 0) {
      end.first_part = hit.part;
      end.first_distance_m = hit.distance_m;
    }
    if (!hit.valid()) {
      end.kind = ChainEnd::Kind::escaped;
      return;
    }
    const OpticalSurface* surface = scene.optical(hit.part);
    if (!surface) {
      end.kind = ChainEnd::Kind::mesh;
      end.hit = hit;
      return;
    }
    if (events >= kMaxOpticalEvents) {
      end.kind = ChainEnd::Kind::truncated;
      return;
    }
    const Eigen::Vector3d p = ray.origin_m + hit.distance_m * ray.direction;
    if (surface->kind == OpticalSurface::Kind::detector) {
      const double r_det = surface->reflectance.value_or(0.0);
      if (ray.direction.z() < 0.0) {
        const Ray mirrored{p, reflect(ray.direction, Eigen::Vector3d::UnitZ()).normalized(), kOpticalTnearM};
        const bool reflects = split ? r_det >= 1.0 : rng.uniform() < r_det;
        if (reflects) {
          reflected = true;
          ray = mirrored;
          continue;
        }
        if (split && r_det > 0.0) {
          ChainEnd progress = end;
          ++progress.events;
          branch(mirrored, throughput * r_det, progress);
          throughput *= 1.0 - r_det;
        }
      }
      end.kind = ChainEnd::Kind::detector;
      end.point = p;
      end.first_on_detector = events == 0;
      // Light reaching the detector's back (never with the generated barrel) is not detected.
      end.on_mask = ray.direction.z() < 0.0 && receiver.mask().transmits(p.x(), p.y());
      return;
    }
    const double coating = surface->reflectance.value_or(-1.0);
    const Eigen::Vector3d d_in = ray.direction;
    ScatterSide side;
    if (!split) {
      const InterfaceEvent e = sample_interface(ray.direction, hit.normal, surface->index_above, surface->index_below,
                                                coating, rng);
      reflected = reflected || e.reflected;
      ray = Ray{p, e.direction, kOpticalTnearM};
      if (scatter(*surface, hit.part, p, d_in, e.direction, e.reflected, throughput, side)) return end_scattered(hit, p, side);
      continue;
    }
    const InterfaceFork f = fork_interface(ray.direction, hit.normal, surface->index_above, surface->index_below, coating);
    if (f.total_internal || f.reflectance >= 1.0) {
      reflected = true;
      ray = Ray{p, f.reflected, kOpticalTnearM};
      if (scatter(*surface, hit.part, p, d_in, f.reflected, true, throughput, side)) return end_scattered(hit, p, side);
      continue;
    }
    if (f.reflectance > 0.0) {
      ChainEnd progress = end;
      ++progress.events;
      double t = throughput * f.reflectance;
      if (scatter(*surface, hit.part, p, d_in, f.reflected, true, t, side)) {
        progress.kind = ChainEnd::Kind::surface_scatter;
        progress.hit = hit;
        progress.point = p;
        progress.side = side;
      }
      branch(Ray{p, f.reflected, kOpticalTnearM}, t, progress);
      throughput *= 1.0 - f.reflectance;
    }
    ray = Ray{p, f.transmitted, kOpticalTnearM};
    if (scatter(*surface, hit.part, p, d_in, f.transmitted, false, throughput, side)) return end_scattered(hit, p, side);
  }
}

}  // namespace

ChainEnd follow_optics(const PstProblem& problem, Ray& ray, Rng& rng, bool& reflected, bool adjoint) {
  ChainEnd end;
  double throughput = 1.0;
  follow_chain(problem, ray, rng, reflected, end, false, throughput, [](const Ray&, double, const ChainEnd&) {},
               nullptr, nullptr, adjoint);
  end.weight = throughput;
  return end;
}

namespace {

// follow_optics with aims at the scattering surfaces it crosses (`hooks`, no roulette).
ChainEnd follow_aimed(const PstProblem& problem, Ray& ray, Rng& rng, bool& reflected, const ChainHooks& hooks) {
  ChainEnd end;
  double throughput = 1.0;
  follow_chain(problem, ray, rng, reflected, end, false, throughput, [](const Ray&, double, const ChainEnd&) {}, &hooks);
  end.weight = throughput;
  return end;
}

}  // namespace

namespace {

bool is_lens_part(const PstProblem& problem, int part) {
  return static_cast<std::size_t>(part) >= problem.first_lens_part;
}

Mechanism mechanism_of(int order, bool reflected, bool optics_scatter) {
  if (optics_scatter) return Mechanism::optics_scatter;
  if (reflected) return Mechanism::ghost;
  return order == 0 ? Mechanism::direct : Mechanism::baffle;
}

// A branch of a path: everything trace_lens_path keeps of it, with the specular chain in progress.
struct PathBranch {
  Ray ray;
  double throughput = 1.0;
  int order = 0;
  int last_part = -1;
  int reflections = 0;  // partial reflections taken by splitting (order 0)
  bool reflected = false, optics_scatter = false;
  bool after_diffuse = false;   // the chain starts at a non-specular mesh vertex
  bool through_optics = false;  // an optical event happened before the first scatter
  // The adjoint's forward pass: the first scatter was lit directly, so only light that scatters at
  // a lens surface later is this pass's (the rest is the adjoint's); surface_scattered: it has.
  bool adjoint_owned = false, surface_scattered = false;
  bool at_vertex = false;       // the branch starts with chain's surface-scatter vertex (split off)
  int prev_surface = -1;        // the chain starts at a scatter on this optical surface's part
  // prev_surface ≥ 0: the densities p_b, p_n of the chain in which that scatter happened (surface_mis).
  double carry_bsdf_pdf = 1.0, carry_nee_pdf = 0.0;
  double prev_pdf = 0.0;
  Eigen::Vector3d prev_vertex = Eigen::Vector3d::Zero();
  ChainEnd chain;                   // the chain's progress (a default one: a new chain from ray)
  Eigen::Vector3d first_direction;  // the chain's first direction (MIS)
};

// Three techniques make a path x → … → a scatter at a lens surface → the detector
// (docs/model.md §5.5): the BSDF at the chain's start x, then the aim at the surface (T1, `which`
// 0); the BSDF at x, then the scatter roulette (T2, 1); the entrance connection at x, then the aim
// (T3, 2). Their path densities p_b·p_A, p_b·q_B, p_n·p_A (p_b, p_n: the BSDF's and the entrance
// connection's densities of the chain's first direction at x; p_b = 1, p_n = 0 for a chain that
// does not start at a non-specular mesh vertex; p_A the aim's, q_B = f cos θ the roulette's) give
// the balance heuristic; NEE only (no MIS): T3 where it can, else T1, else T2.
double surface_mis(int which, double p_b, double p_n, double p_a, double q_b, bool mis) {
  const double d[3] = {p_b * p_a, p_b * q_b, p_n * p_a};
  if (mis) {
    const double sum = d[0] + d[1] + d[2];
    return sum > 0 ? d[which] / sum : 0.0;
  }
  const int best = d[2] > 0 ? 2 : d[0] > 0 ? 0 : 1;
  return which == best ? 1.0 : 0.0;
}

bool lens_scatters(const Scene& scene) {
  for (std::size_t part = scene.mesh_part_count(); part < scene.part_count(); ++part)
    if (scene.optical(static_cast<int>(part))->scatter) return true;
  return false;
}

}  // namespace

void trace_lens_path(const PathContext& c, Ray ray, Rng& rng, Tally& tally) {
  const Scene& scene = *c.problem.scene;
  const Receiver& receiver = c.problem.receiver;
  PathScore score;
  auto add = [&](double value, int order, int part, Mechanism mechanism, const Eigen::Vector3d& at) {
    const double v = value * c.score_scale;
    if (c.hook) (*c.hook)(Eigen::Vector2d(at.x(), at.y()), v, order);
    if (order == 0) {
      score.direct += v;
    } else {
      score.scattered += v;
      tally.by_part[static_cast<std::size_t>(part)] += v;
    }
    tally.by_order[static_cast<std::size_t>(order)] += v;
    tally.by_mechanism[static_cast<std::size_t>(mechanism)] += v;
  };

  // Branches split off and not yet traced, last in first out: the order, and so every draw from
  // rng, is fixed by the path alone. Pure roulette never allocates.
  std::vector<PathBranch> pending;
  PathBranch b;
  b.ray = ray;
  b.prev_vertex = ray.origin_m;
  tally.energy.injected += 1.0;
  // Lens-surface scatter: where the adjoint's forward pass also follows directly lit light.
  const bool scattering_lens = lens_scatters(scene);
  // Light the adjoint scores itself does not score here (PathBranch::adjoint_owned).
  auto owned = [&] { return !b.adjoint_owned || b.surface_scattered; };

  // The densities p_b, p_n (surface_mis) of the current chain, from its progress.
  auto chain_densities = [&](const ChainEnd& progress, double& p_b, double& p_n) {
    p_b = 1.0, p_n = 0.0;
    if (!b.after_diffuse) return;
    p_b = b.prev_pdf;
    if (c.nee && progress.first_part == entrance_part(scene))
      p_n = entrance_pdf(scene, b.prev_vertex, b.first_direction, progress.first_distance_m);
  };
  // Next-event estimation of a lens surface's scatter (surface_scatter.h): a direction aimed at the
  // mask through the rest of the lens, its specular chain traced, each term scoring in its own
  // part; `weight(p_A, q_B)` the technique's MIS weight.
  auto aim = [&](const ScatterSide& side, int part, const Eigen::Vector3d& p, double t, int order,
                 const auto& weight) {
    const OpticalSurface& surface = *scene.optical(part);
    if (!c.nee || order > c.options.max_order || !aims_at_field(surface)) return;
    const FieldLink link = sample_field(surface, receiver.mask(), p, rng);
    if (!link.valid) return;
    const Eigen::Vector3d local = side.frame.to_local(link.direction);
    if (!(local.z() < 0)) return;
    std::array<double, LensScatter::kMaxTerms> per_term{};
    const double f = side.model->eval(side.in, local, per_term.data());
    const double q = f * -local.z();
    if (!(q > 0)) return;
    Ray connection{p, link.direction, kOpticalTnearM};
    bool connection_reflected = b.reflected;
    const ChainEnd e = follow_optics(c.problem, connection, rng, connection_reflected);
    if (e.kind != ChainEnd::Kind::detector || !e.on_mask) return;
    const double value = t * q / link.pdf_sr * e.weight * weight(link.pdf_sr, q);
    if (!(value > 0)) return;
    for (std::size_t i = 0; i < side.model->term_count(); ++i)
      if (per_term[i] > 0)
        add(value * per_term[i] / f, order, static_cast<int>(c.problem.surface_term_part(part, i)),
            Mechanism::optics_scatter, e.point);
  };
  // The path's own chains: T1 (surface_mis) against the roulette that follows.
  ChainHooks hooks;
  hooks.aim = [&](const ScatterSide& side, int part, const Eigen::Vector3d& p, double t, const ChainEnd& progress) {
    double p_b = 1.0, p_n = 0.0;
    chain_densities(progress, p_b, p_n);
    aim(side, part, p, t, b.order + 1,
        [&](double p_a, double q) { return surface_mis(0, p_b, p_n, p_a, q, c.mis); });
  };
  for (;;) {
    while (true) {
      ChainEnd end;
      double chain_absorbed = 0.0;
      if (b.at_vertex) {  // split off at a surface where it scattered
        end = b.chain;
        b.at_vertex = false;
      } else {
        if (b.chain.events == 0) b.first_direction = b.ray.direction;
        // Order-0 light splits at partial reflections until it has taken max_ghost_order of them.
        const bool split = b.order == 0 && b.reflections < c.options.max_ghost_order;
        auto branch = [&](const Ray& reflected_ray, double throughput, const ChainEnd& progress) {
          PathBranch r = b;
          r.ray = reflected_ray;
          r.throughput = throughput;
          r.reflections = b.reflections + 1;
          r.reflected = true;
          r.chain = progress;
          r.at_vertex = progress.kind == ChainEnd::Kind::surface_scatter;
          pending.push_back(std::move(r));
        };
        follow_chain(c.problem, b.ray, rng, b.reflected, b.chain, split, b.throughput, branch, &hooks, &chain_absorbed);
        end = b.chain;
      }
      b.chain = ChainEnd{};  // the next chain (after a scatter) starts afresh
      tally.energy.absorbed += chain_absorbed;
      double throughput = b.throughput;
      if (end.kind == ChainEnd::Kind::escaped) {
        tally.energy.escaped += throughput;
        break;
      }
      if (end.kind == ChainEnd::Kind::truncated) {
        tally.energy.truncated += throughput;
        break;
      }
      if (end.kind == ChainEnd::Kind::detector) {
        if (!end.on_mask) {
          tally.energy.absorbed += throughput;
          break;
        }
        tally.energy.received += throughput;
        double weight = owned() ? 1.0 : 0.0;
        if (b.prev_surface >= 0 && c.nee) {
          // The same light as an aimed connection at that surface (T1, T3 of surface_mis)?
          const double p_a = field_pdf(*scene.optical(b.prev_surface), receiver.mask(), b.prev_vertex, b.first_direction);
          weight *= surface_mis(1, b.carry_bsdf_pdf, b.carry_nee_pdf, p_a, b.prev_pdf, c.mis);
        }
        if (b.after_diffuse && c.nee) {
          // The same light as a next-event connection of the previous vertex (window or detector)?
          double p_nee = 0.0;
          if (end.first_part == entrance_part(scene))
            p_nee = entrance_pdf(scene, b.prev_vertex, b.first_direction, end.first_distance_m);
          if (end.first_on_detector && inside_lens(receiver, b.prev_vertex))
            p_nee = detector_pdf(receiver, b.prev_vertex, b.first_direction);
          if (p_nee > 0.0) weight *= c.mis ? b.prev_pdf / (b.prev_pdf + p_nee) : 0.0;
        }
        if (weight > 0.0)
          add(throughput * weight, b.order, b.last_part, mechanism_of(b.order, b.reflected, b.optics_scatter), end.point);
        break;
      }
      if (end.kind == ChainEnd::Kind::surface_scatter) {
        // A scatter at a lens surface (the roulette of follow_chain chose it, weight unchanged): a
        // direction from the side's lobe, the chain goes on from the surface.
        if (b.order == c.options.max_order) {
          tally.energy.truncated += throughput;
          break;
        }
        // A split branch keeps its weight here (unlike at a mesh vertex): the aims at this crossing
        // already carried it, and a roulette back to weight 1 would make its rare survivors' aims
        // a heavy tail.
        const LensScatter::Sample s = end.side.model->sample(end.side.in, rng);
        if (!s.valid) {
          tally.energy.absorbed += b.throughput;
          break;
        }
        chain_densities(end, b.carry_bsdf_pdf, b.carry_nee_pdf);
        ++b.order;
        b.last_part = static_cast<int>(c.problem.surface_term_part(end.hit.part, s.term));
        b.optics_scatter = b.surface_scattered = b.through_optics = true;
        b.after_diffuse = false;
        b.prev_surface = end.hit.part;
        b.prev_pdf = end.side.in.tis * s.pdf_sr;  // q_B = f cos θ: the roulette's chance times the lobe's density
        b.prev_vertex = end.point;
        b.ray = Ray{end.point, end.side.frame.to_world(s.direction).normalized(), kOpticalTnearM};
        continue;
      }
      const Hit& hit = end.hit;
      b.through_optics = b.through_optics || end.events > 0;
      const bool directly_lit = b.order == 0 && !b.through_optics && c.options.first_scatter_through_optics_only;
      if (b.order == c.options.max_order || (directly_lit && !scattering_lens)) {
        tally.energy.truncated += throughput;
        break;
      }
      if (directly_lit) b.adjoint_owned = true;
      // Order-0 light that splitting has weighted (throughput < 1: T^k, or R·… on a reflected branch)
      // meets its first scatter: a roulette with survival q = throughput brings it back to weight 1,
      // so the branches of one source path carry on as one path on average (Σ throughputs = 1)
      // instead of each scattering through the baffle as a full path.
      if (b.order == 0 && c.options.max_ghost_order > 0 && b.throughput < 1.0) {
        if (rng.uniform() >= b.throughput) {
          tally.energy.roulette -= b.throughput;
          break;
        }
        tally.energy.roulette += 1.0 - b.throughput;
        throughput = b.throughput = 1.0;
      }
      ++b.order;
      b.last_part = hit.part;
      b.optics_scatter = b.optics_scatter || is_lens_part(c.problem, hit.part);
      const ScatterModel& model = c.problem.materials[static_cast<std::size_t>(hit.part)];
      if (model.is_absorber()) {
        tally.energy.absorbed += throughput;
        break;
      }
      const Eigen::Vector3d p = b.ray.origin_m + hit.distance_m * b.ray.direction;
      const Eigen::Vector3d n = hit.normal.dot(b.ray.direction) < 0 ? hit.normal : Eigen::Vector3d(-hit.normal);
      const Frame frame = Frame::from_normal(n);
      const Eigen::Vector3d wi = frame.to_local(-b.ray.direction);

      // Next-event estimation: a point of the lens's entrance surface, then that connection's own
      // chain (a roulette: a connection never splits), aiming at every scattering surface it
      // crosses (T3 of surface_mis) and passing its specular fraction.
      if (c.nee && !model.is_specular()) {
        const EntranceLink link = sample_entrance(scene, p, rng);
        if (link.valid) {
          const Eigen::Vector3d wo = frame.to_local(link.direction);
          const double f = wo.z() > 0 ? model.eval(wi, wo) : 0.0;
          if (f > 0) {
            // Unoccluded: the chain's first hit is the entrance at the sampled point.
            auto reached = [&](const ChainEnd& e) {
              return e.first_part == entrance_part(scene) &&
                     std::abs(e.first_distance_m - link.distance_m) <= 1e-6 * link.distance_m + scene.offset_m();
            };
            const double p_b = model.pdf(wi, wo), p_n = 1.0 / link.factor;
            ChainHooks connection_hooks;
            connection_hooks.roulette = false;
            connection_hooks.aim = [&](const ScatterSide& side, int part, const Eigen::Vector3d& at, double t,
                                       const ChainEnd& progress) {
              if (!reached(progress)) return;
              aim(side, part, at, throughput * f * wo.z() * link.factor * t, b.order + 1,
                  [&](double p_a, double q) { return surface_mis(2, p_b, p_n, p_a, q, c.mis); });
            };
            Ray connection{scene.leave_surface(p, n, link.direction), link.direction};
            bool connection_reflected = b.reflected;
            const ChainEnd e = scattering_lens ? follow_aimed(c.problem, connection, rng, connection_reflected, connection_hooks)
                                               : follow_optics(c.problem, connection, rng, connection_reflected);
            if (reached(e) && e.kind == ChainEnd::Kind::detector && e.on_mask && owned()) {
              const double mis_weight = c.mis ? 1.0 / (1.0 + model.pdf(wi, wo) * link.factor) : 1.0;
              add(throughput * f * wo.z() * link.factor * e.weight * mis_weight, b.order, hit.part,
                  mechanism_of(b.order, connection_reflected, b.optics_scatter), e.point);
            }
          }
        }
      }

      // … and, inside the lens, a point of the mask on the detector (absorbed: 1 − R_det).
      if (c.nee && !model.is_specular() && owned() && inside_lens(receiver, p)) {
        const DetectorLink link = sample_detector(receiver, p, rng);
        if (link.valid) {
          const Eigen::Vector3d wo = frame.to_local(link.direction);
          const double f = wo.z() > 0 ? model.eval(wi, wo) : 0.0;
          if (f > 0) {
            Ray shadow{scene.leave_surface(p, n, link.direction), link.direction};
            shadow.tfar_m = link.distance_m * (1.0 - 1e-9) - scene.offset_m();
            if (!scene.occluded(shadow)) {
              const double mis_weight = c.mis ? 1.0 / (1.0 + model.pdf(wi, wo) * link.factor) : 1.0;
              add(throughput * f * wo.z() * link.factor * (1.0 - receiver.lens().detector_reflectance) * mis_weight,
                  b.order, hit.part, mechanism_of(b.order, b.reflected, b.optics_scatter), link.target);
            }
          }
        }
      }

      const ScatterSample s = model.sample(wi, rng);
      if (!s.valid) {
        tally.energy.absorbed += throughput;
        break;
      }
      tally.energy.absorbed += throughput * (1.0 - s.weight);
      b.throughput *= s.weight;
      b.after_diffuse = !s.specular;
      b.prev_surface = -1;
      b.prev_pdf = s.pdf_sr;
      b.prev_vertex = p;
      if (c.options.russian_roulette && b.throughput < c.options.roulette_threshold) {
        const double q = b.throughput / c.options.roulette_threshold;
        if (rng.uniform() >= q) {
          tally.energy.roulette -= b.throughput;
          break;
        }
        tally.energy.roulette += c.options.roulette_threshold - b.throughput;
        b.throughput = c.options.roulette_threshold;
      }
      const Eigen::Vector3d wo_world = frame.to_world(s.wo).normalized();
      b.ray.origin_m = scene.leave_surface(p, n, wo_world);
      b.ray.direction = wo_world;
      b.ray.tnear_m = 0.0;
    }
    if (pending.empty()) break;
    b = std::move(pending.back());
    pending.pop_back();
  }
  tally.add_path(score);
}

}  // namespace stray::raytrace
