// Forward paths through a traced lens (raytrace/traced_lens.h, docs/model.md §5).
//
// A path is a sequence of specular chains (refractions and reflections at optical surfaces and at
// the detector, raytrace/dielectric_interface.h; no weight change: the Fresnel choice is a roulette)
// joined at mesh vertices (baffle and lens mechanical parts) where the scatter models act as in the
// ideal-lens path. A chain that the detector absorbs inside the mask scores the path's throughput.
// Next-event estimation at a non-specular vertex above the exit plane aims at a uniform point of the
// exit disk (receiver.sample_connection) and follows that connection's own specular chain through
// the lens; it scores when that chain is absorbed inside the mask. A BSDF-sampled chain whose first
// segment crosses the exit disk is the same light: the two share it by the balance heuristic (MIS),
// or, NEE only, the BSDF chain does not score. Chains that do not start with such a crossing (from a
// vertex below the exit plane, or via a baffle mirror) are not sampled by NEE and score in full.
#include <cmath>

#include "raytrace/dielectric_interface.h"
#include "raytrace/forward_path.h"
#include "raytrace/scatter_frame.h"

namespace stray::raytrace {

ChainEnd follow_optics(const PstProblem& problem, Ray& ray, Rng& rng, bool& reflected) {
  const Scene& scene = *problem.scene;
  const Receiver& receiver = problem.receiver;
  ChainEnd end;
  for (int events = 0;; ++events) {
    const Hit hit = scene.intersect(ray);
    if (events == 0) end.first_crossed = receiver.cross(ray.origin_m, ray.direction, hit.distance_m).through_aperture;
    if (!hit.valid()) {
      end.kind = ChainEnd::Kind::escaped;
      return end;
    }
    const OpticalSurface* surface = scene.optical(hit.part);
    if (!surface) {
      end.kind = ChainEnd::Kind::mesh;
      end.hit = hit;
      return end;
    }
    if (events >= kMaxOpticalEvents) {
      end.kind = ChainEnd::Kind::truncated;
      return end;
    }
    const Eigen::Vector3d p = ray.origin_m + hit.distance_m * ray.direction;
    if (surface->kind == OpticalSurface::Kind::detector) {
      const double r_det = surface->reflectance.value_or(0.0);
      if (ray.direction.z() < 0.0 && rng.uniform() < r_det) {
        reflected = true;
        ray = Ray{p, reflect(ray.direction, Eigen::Vector3d::UnitZ()).normalized(), kOpticalTnearM};
        continue;
      }
      end.kind = ChainEnd::Kind::detector;
      end.point = p;
      // Light reaching the detector's back (never with the generated barrel) is not detected.
      end.on_mask = ray.direction.z() < 0.0 && receiver.mask().transmits(p.x(), p.y());
      return end;
    }
    const InterfaceEvent e = sample_interface(ray.direction, hit.normal, surface->index_above, surface->index_below,
                                              surface->reflectance.value_or(-1.0), rng);
    reflected = reflected || e.reflected;
    ray = Ray{p, e.direction, kOpticalTnearM};
  }
}

namespace {

bool is_lens_part(const PstProblem& problem, int part) {
  return static_cast<std::size_t>(part) >= problem.first_lens_part;
}

Mechanism mechanism_of(int order, bool reflected, bool optics_scatter) {
  if (optics_scatter) return Mechanism::optics_scatter;
  if (reflected) return Mechanism::ghost;
  return order == 0 ? Mechanism::direct : Mechanism::baffle;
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

  double throughput = 1.0;
  int order = 0;
  int last_part = -1;
  bool reflected = false, optics_scatter = false;
  bool after_diffuse = false;  // the chain starts at a non-specular vertex
  double prev_pdf = 0.0;
  Eigen::Vector3d prev_vertex = ray.origin_m;
  tally.energy.injected += 1.0;
  while (true) {
    const Eigen::Vector3d first_direction = ray.direction;
    const ChainEnd end = follow_optics(c.problem, ray, rng, reflected);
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
      double weight = 1.0;
      if (after_diffuse && end.first_crossed && c.nee) {
        const double p_nee = receiver.connection_pdf(prev_vertex, first_direction);
        weight = c.mis ? prev_pdf / (prev_pdf + p_nee) : 0.0;
      }
      if (weight > 0.0) add(throughput * weight, order, last_part, mechanism_of(order, reflected, optics_scatter), end.point);
      break;
    }
    const Hit& hit = end.hit;
    if (order == c.options.max_order) {
      tally.energy.truncated += throughput;
      break;
    }
    ++order;
    last_part = hit.part;
    optics_scatter = optics_scatter || is_lens_part(c.problem, hit.part);
    const ScatterModel& model = c.problem.materials[static_cast<std::size_t>(hit.part)];
    if (model.is_absorber()) {
      tally.energy.absorbed += throughput;
      break;
    }
    const Eigen::Vector3d p = ray.origin_m + hit.distance_m * ray.direction;
    const Eigen::Vector3d n = hit.normal.dot(ray.direction) < 0 ? hit.normal : Eigen::Vector3d(-hit.normal);
    const Frame frame = Frame::from_normal(n);
    const Eigen::Vector3d wi = frame.to_local(-ray.direction);

    // Next-event estimation: a point of the exit disk, then that connection's own chain.
    if (c.nee && !model.is_specular()) {
      const Receiver::Connection link = receiver.sample_connection(p, rng);
      if (link.valid) {
        const Eigen::Vector3d wo = frame.to_local(link.direction);
        const double f = wo.z() > 0 ? model.eval(wi, wo) : 0.0;
        if (f > 0) {
          Ray connection{scene.leave_surface(p, n, link.direction), link.direction};
          bool connection_reflected = reflected;
          const ChainEnd e = follow_optics(c.problem, connection, rng, connection_reflected);
          if (e.first_crossed && e.kind == ChainEnd::Kind::detector && e.on_mask) {
            const double mis_weight = c.mis ? 1.0 / (1.0 + model.pdf(wi, wo) * link.factor) : 1.0;
            add(throughput * f * wo.z() * link.factor * mis_weight, order, hit.part,
                mechanism_of(order, connection_reflected, optics_scatter), e.point);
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
    throughput *= s.weight;
    after_diffuse = !s.specular;
    prev_pdf = s.pdf_sr;
    prev_vertex = p;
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

}  // namespace stray::raytrace
