// libFuzzer target: any bytes as a --config file. The strict reader, the config and
// the tuning parsers must either accept them or throw InputError — never crash, hang, leak or
// throw anything else (which aborts the run and is a finding).
#include <cstddef>
#include <cstdint>
#include <string>

#include "quadtune/io/config.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/io/tune_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadtune;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Config cfg = parse_config(parse_json_text(text, "fuzz.json"), "fuzz.json");
    if (!cfg.gains_json.is_null())
      parse_gains(cfg.gains_json, "fuzz.json", cfg.mission.controller.kind,
                  cfg.mission.scenario.kind, "/gains");
    if (!cfg.tuning.is_null()) {
      TuningSettings s;
      s.problem.base = cfg.mission;
      for (const Scenario& sc : cfg.scenarios) s.problem.scenarios.push_back({sc, 1.0});
      parse_tuning(cfg.tuning, "fuzz.json", "/tuning", &s);
    }
  } catch (const InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
