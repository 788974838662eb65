// A stop request (Ctrl-C: core/interrupt.h) ends an estimator within one block of paths:
// every block starts with throw_if_stopped(), and a block of 1024 paths takes milliseconds, so a
// run of millions of paths requested to stop must throw stray::Interrupted well within a second
// (here: < 1 s after the request, from another thread, as the signal handler does), and a request
// made before the run stops it before any path.
#include "core/interrupt.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "core/units.h"
#include "raytrace/adjoint_estimator.h"
#include "raytrace/forward_estimator.h"
#include "raytrace/material_map.h"
#include "raytrace/test_meshes.h"

namespace stray::raytrace {
namespace {

struct VanedTube {
  Scene scene{test::mesh_of({test::tube_part("tube", 0.028, 0.0, 0.1, 32),
                             test::annulus_part("vane_1", 0.02, 0.028, 0.05, 32, true)})};
  PstProblem problem;
  std::vector<SourceDirection> dirs{{deg_to_rad(20.0), 0.0}, {deg_to_rad(50.0), 0.0}};
  VanedTube() {
    problem.scene = &scene;
    problem.materials = assign_materials({parse_material_rule("*=lambertian:0.3", "test")}, scene.part_names());
    problem.receiver = Receiver::exit_aperture(0.028);
  }
};

TEST(Interrupt, RequestBeforeTheRunStopsIt) {
  VanedTube t;
  PstOptions options;
  options.paths_per_angle = 10'000;
  request_stop();
  EXPECT_TRUE(stop_requested());
  EXPECT_THROW(estimate_forward(t.problem, t.dirs, options, true), Interrupted);
  EXPECT_THROW(estimate_adjoint(t.problem, t.dirs, options), Interrupted);
  clear_stop_request();
  EXPECT_FALSE(stop_requested());
  EXPECT_NO_THROW(estimate_forward(t.problem, t.dirs, options, true));
}

TEST(Interrupt, LongRunsStopWithinASecondOfTheRequest) {
  VanedTube t;
  PstOptions options;
  options.paths_per_angle = 20'000'000;  // a minute of work or more
  for (PstMethod method : {PstMethod::forward, PstMethod::adjoint}) {
    clear_stop_request();
    std::chrono::steady_clock::time_point requested;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      requested = std::chrono::steady_clock::now();
      request_stop(15);  // as SIGTERM
    });
    EXPECT_THROW(compute_pst(t.problem, t.dirs, method, options), Interrupted);
    const auto stopped = std::chrono::steady_clock::now();
    stopper.join();
    const double latency_s = std::chrono::duration<double>(stopped - requested).count();
    std::printf("%s stopped %.3f s after the request\n", method_name(method), latency_s);
    EXPECT_LT(latency_s, 1.0);
    EXPECT_EQ(stop_signal(), 15);
  }
  clear_stop_request();
}

}  // namespace
}  // namespace stray::raytrace
