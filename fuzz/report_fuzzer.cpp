// libFuzzer target: any bytes as a report handed to quadtune-report. Every reader
// (report_readers.hpp), and the loop analysis of each loop transfer it accepts, must either
// accept the document or throw InputError (and so must the trajectory CSV reader) — never crash,
// hang or throw anything else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/io/report_readers.hpp"
#include "quadtune/linear/loop_response.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadtune;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto quietly = [](auto&& read) {
    try {
      read();
    } catch (const InputError&) {
    }
  };
  quietly([&] { read_trajectory_csv(text, "fuzz.csv"); });  // the trajectory CSV reader
  nlohmann::ordered_json j;
  try {
    j = parse_ordered_json_text(text, "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  quietly([&] { read_sim_report(j, "fuzz.json"); });
  quietly([&] { read_tune_report(j, "fuzz.json"); });
  quietly([&] { read_comparison_report(j, "fuzz.json"); });
  quietly([&] {
    const LinearizeReportView v = read_linearize_report(j, "fuzz.json");
    // What quadtune-report draws for each loop (small loops only: the fuzzer's inputs are).
    for (const LinearizeReportView::Loop& l : v.loops)
      if (l.loop_transfer.A.rows() <= 24) loop_response(l.loop_transfer);
  });
  return 0;
}
