#pragma once
// Adjoint (backward) PST estimator (issue 4): paths start on the receiver and one set of paths
// scores every source direction of the grid at once.
//  - exit:  a uniform point y on the exit disk, a cosine-weighted direction up into the baffle;
//           start weight W0 = π (PST = E[L_in(y, ω)]·π/E_in for these densities);
//  - focal: a uniform point m on the mask mapped through the ideal lens to the direction
//           ω ∝ −(m_x, m_y, −f), from a uniform point on the lens; W0 = πR²·cos⁴γ/f².
// At every non-specular vertex x of the adjoint path (throughput β), for every source direction
// s_j: score W0·β·f(s_j → towards the previous vertex)·cos θ_s·V(x, s_j), V = 1 when the ray from
// x towards s_j leaves the scene unobstructed. Continuation samples the (reciprocal) scatter
// model, with the same Russian roulette and maximum order as the forward method; an adjoint ray
// that crosses the aperture disk going down ends (the optics absorb it).
// The scattered part comes from the adjoint paths. The direct part (order 0), at the exit
// receiver, from the exit side (raytrace/exit_direct.h, exact per direction): each direction
// from every 8th path (its own stratum, its own count), a point of the exit disk and one shadow
// ray (with fewer than 4096 paths, every path); at the focal receiver from a forward pass limited
// to order 0 (one ray per path). Paths whose vertex nearest the source is a mirror are not
// sampled (a delta lobe never connects to a point source): use the forward method for mirror
// parts. Through a traced lens the adjoint path refracts and reflects through the optics (the same
// Fresnel roulette, raytrace/dielectric_interface.h) and starts on the detector mask (a uniform
// point, a cosine-weighted direction up, W0 = π(1 − R_det)); a vertex lit only through the lens
// (a shadow ray to the source meets a lens surface) cannot be connected, so the forward pass there
// also traces, with next-event estimation, every path whose first scatter is reached through the
// optics (and only those): the two estimates are disjoint, complete and added. With the ideal
// lens's lumped scatter (raytrace/lens_scatter.h, docs/model.md §5.3) the start point y is the
// pupil vertex: every source direction whose shadow ray from y leaves the baffle scores
// W0·f(−s_j → d)·cos θ_j (order 1), then the path goes on unscattered (weight T_s/(1 − q)) or,
// with probability q = 1/2, from an incoming direction sampled from the scatter (its weight/q).
// Each path uses Rng(seed, kAdjointStream, path index); blocks merge in a fixed order.
//
// Shadow rays predicted blocked (they miss the entrance cap or cross an opaque ring of the baffle,
// raytrace/sky_predictor.h) are traced with probability 1/64 and weight 64, one draw per vertex
// for all of them (unbiased; where the prediction is right, as on every generated baffle, the
// numbers are those of tracing every ray). A vertex visits only the directions whose rays cross
// the cap (raytrace/direction_fans.h) unless that draw traces the predicted-blocked ones.
//
// estimate_adjoint_binned (issue 16, docs/model.md §1.11): the same paths, but at each vertex
// deeper than one cap radius (and at the lumped scatter's pupil) kEscapeSamples directions s are
// drawn from the escape sampler (through the entrance opening, a cosine-weighted share for the
// rest of the hemisphere) instead of one shadow ray per fixed direction; each unobstructed one
// adds W0·β·f·cos θ_s/(M·p(s)·Ω_k) to every bin k about a requested direction that contains s
// (raytrace/direction_bins.h, widths options.bin_theta_rad, options.bin_psi_rad). Vertices nearer
// the top send one shadow ray per bin, towards a direction drawn uniformly in it. The scattered
// part is then the PST averaged over each bin (a bin of 0.5° changes a PST falling a decade per
// 5° by under 0.1 %, docs/model.md §1.11). The direct part as above (exact per direction).
#include <span>

#include "raytrace/pst_problem.h"

namespace stray::raytrace {

PstCurve estimate_adjoint(const PstProblem& problem, std::span<const SourceDirection> directions,
                          const PstOptions& options);
PstCurve estimate_adjoint_binned(const PstProblem& problem, std::span<const SourceDirection> directions,
                                 const PstOptions& options);

}  // namespace stray::raytrace
