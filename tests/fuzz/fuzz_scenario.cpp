// libFuzzer target: the scenario parser and schema check (study/scenario.h) on arbitrary bytes, then
// stage 0 of `stray run` (setup_run: every range check, the generated baffle, the albedo cases)
// when the scenario names no file to read (baffle.mesh, earth.grid_file, a table: term in
// optics.lens_scatter), so the fuzzer never
// opens an arbitrary path.
#include "study/run_setup.h"
#include "study/scenario.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return stray::fuzz::feed(data, size, [](std::istream& in) {
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const auto scenario = stray::study::Scenario::parse(text, "/nonexistent/fuzz.toml");
    (void)scenario.to_json().dump();
    if (scenario.given("baffle.mesh") || scenario.given("earth.grid_file")) return;
    if (scenario.string("optics.lens_scatter").find("table:") != std::string::npos) return;  // reads a file
    (void)stray::study::setup_run(scenario, true, 1);
  });
}
