// quadtune-report: turns sim, tune, linearize and comparison JSON (and trajectory CSV) into
// DIR/report.md, a self-contained DIR/index.html and DIR/*.svg. With no arguments it flies the
// embedded default (thesis PID on aerodrome) and reports that.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/tool_main.hpp"
#include "document.hpp"
#include "quadtune/io/config.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/io/sim_report.hpp"
#include "sections.hpp"

using namespace quadtune;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{
      "quadtune-report: write a report (Markdown, self-contained HTML, SVG figures) from the\n"
      "JSON of quadtune-sim, -tune, -linearize and -bench, and trajectory CSV files. A CSV\n"
      "is paired with the sim JSON of the same name (run.csv with run.json). With no files it\n"
      "flies the thesis PID on aerodrome and reports that.",
      "quadtune-report"};
  std::vector<std::string> inputs;
  std::string out_dir = "report", title = "quadtune report";
  app.add_option("files", inputs, "JSON reports and trajectory CSV files");
  app.add_option("--out", out_dir, "output directory (default: report)");
  app.add_option("--title", title, "title of the report");
  app.footer("Exit codes: 0 ok, 1 internal error, 2 bad input (nothing written).");

  return tools::run_tool(app, argc, argv, [&]() -> int {
    report::Document doc;
    doc.heading(1, title);
    struct Input {
      std::string file, stem;
      nlohmann::ordered_json json;
      bool is_csv = false;
      std::string csv_text;  // the embedded default's trajectory, in memory (no file)
    };
    std::vector<Input> list;
    // Inputs are held together while the report is drawn: their number and size are bounded.
    constexpr size_t kMaxInputs = 1000;
    constexpr std::uintmax_t kMaxTotalBytes = std::uintmax_t{256} << 20;
    if (inputs.size() > kMaxInputs)
      throw InputError("quadtune-report reads at most 1000 files, got " +
                       std::to_string(inputs.size()));
    std::uintmax_t total = 0;  // JSON is held whole; a CSV is streamed (report_readers.hpp)
    for (const std::string& f : inputs) {
      std::error_code ec;
      if (fs::path(f).extension() != ".csv" && fs::is_regular_file(f, ec))
        total += fs::file_size(f, ec);
    }
    if (total > kMaxTotalBytes)
      throw InputError("the JSON inputs hold " + std::to_string(total >> 20) +
                       " MiB together; a report reads at most 256 MiB of them");
    check_output_directory(out_dir);  // before reading and drawing
    for (const std::string& f : inputs) {
      Input in{f, fs::path(f).stem().string(), {}, fs::path(f).extension() == ".csv", {}};
      if (!in.is_csv) {
        in.json = read_ordered_json_file(f);  // keeps the order of the gains
      }
      list.push_back(std::move(in));
    }
    if (list.empty()) {  // the embedded default
      Config cfg = default_config();
      cfg.mission.simulation.log_every_steps = 10;
      const QuadrotorRun run = run_mission(cfg.mission);
      list.push_back({"aerodrome.json", "aerodrome", sim_report(cfg.mission, run), false, {}});
      list.push_back({"aerodrome.csv", "aerodrome", {}, true, trajectory_csv(run.trajectory)});
    }
    // Validate every input's kind before drawing anything.
    for (Input& in : list) {
      if (in.is_csv) continue;
      if (!in.json.is_object() || !in.json.contains("schema") || !in.json["schema"].is_string())
        throw InputError(in.file + ": /schema: missing: not a quadtune report");
      const std::string s = in.json["schema"];
      if (s.rfind("quadtune.sim/", 0) != 0 && s.rfind("quadtune.tune/", 0) != 0 &&
          s.rfind("quadtune.linearize/", 0) != 0 && s.rfind("quadtune.comparison/", 0) != 0)
        throw InputError(in.file + ": /schema: unknown kind \"" + s +
                         "\" (expected quadtune.sim, .tune, .linearize or .comparison)");
    }
    std::vector<report::Csv> csvs;
    for (const Input& in : list)
      if (in.is_csv)
        csvs.push_back(in.csv_text.empty() ? report::read_csv(in.file)
                                           : read_trajectory_csv(in.csv_text, in.file));
    std::vector<bool> used(csvs.size(), false);
    auto find_csv = [&](const std::string& stem) -> const report::Csv* {
      for (size_t k = 0; k < csvs.size(); ++k)
        if (!used[k] && fs::path(csvs[k].file).stem().string() == stem) {
          used[k] = true;
          return &csvs[k];
        }
      return nullptr;
    };
    try {
      for (const Input& in : list) {
        if (in.is_csv) continue;
        const std::string s = in.json["schema"];
        if (s.rfind("quadtune.sim/", 0) == 0)
          report::add_sim(doc, in.json, in.file, find_csv(in.stem), in.stem);
        else if (s.rfind("quadtune.tune/", 0) == 0)
          report::add_tune(doc, in.json, in.file, in.stem);
        else if (s.rfind("quadtune.linearize/", 0) == 0)
          report::add_linearize(doc, in.json, in.file, in.stem);
        else
          report::add_comparison(doc, in.json, in.file, in.stem);
      }
      for (size_t k = 0; k < csvs.size(); ++k)
        if (!used[k])
          report::add_trajectory(doc, csvs[k], nullptr, fs::path(csvs[k].file).stem().string());
    } catch (const nlohmann::json::exception& e) {
      throw InputError(std::string("an input has a value of the wrong type: ") + e.what());
    }
    // Every file of the report appears together, in a directory made whole or not at all.
    std::vector<std::pair<std::string, std::string>> files = doc.files();
    files.emplace_back("report.md", doc.markdown());
    files.emplace_back("index.html", doc.html(title));
    write_directory_atomic(out_dir, files);
    std::fprintf(stderr, "quadtune-report: %zu figures -> %s/index.html, %s/report.md\n",
                 doc.files().size(), out_dir.c_str(), out_dir.c_str());
    return tools::kExitOk;
  });
}
