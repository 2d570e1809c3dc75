// quadtune-linearize: trim at hover, open- and closed-loop linear models, and the margins of
// each loop broken in turn → linearize report JSON. With no arguments: the thesis vehicle and
// the thesis PID gains (Table 3.3) at hover at the origin.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/mission_args.hpp"
#include "common/tool_main.hpp"
#include "quadtune/io/linearize_report.hpp"

using namespace quadtune;

int main(int argc, char** argv) {
  CLI::App app{
      "quadtune-linearize: linearize the closed loop about hover and report eigenvalues and the\n"
      "gain, phase, delay and disk margins of each loop (U1 … U4, ux, uy), with L(s) exported.\n"
      "With no arguments: the thesis vehicle with the thesis PID gains, hovering at the origin.",
      "quadtune-linearize"};
  std::string config_path, controller, gains_path, out_path, scenario, hover = "0,0,0,0";
  int threads = 1;
  unsigned long seed = 0;
  app.add_option("--config", config_path, "configuration JSON (vehicle, controller, gains, ...)");
  std::string vehicle_arg;
  app.add_option("--vehicle", vehicle_arg,
                 "vehicle: thesis (default), x500, crazyflie, or a vehicle JSON file");
  app.add_option("--controller", controller,
                 controller_names_help() + " (adaptive estimates frozen)");
  app.add_option("--gains", gains_path,
                 "gains JSON: a gains object or a tune report; or a PX4 FILE.params (px4)");
  app.add_option("--scenario", scenario,
                 "linearize the plant of this scenario (its perturbation; default: nominal)");
  app.add_option("--hover", hover, "hover point x,y,z [m],psi [rad] (default 0,0,0,0)");
  app.add_option("--out", out_path, "write the report here (default: stdout)");
  bool sampled = false;
  app.add_flag("--sampled", sampled,
               "sampled-data (ZOH) model over the controller period instead of the "
               "continuous-time one: L(z) at z = e^{jwT}, margins lower by about wT/2");
  app.add_option("--threads", threads, "accepted for symmetry with the other tools")
      ->check(tools::integer_in(1, tools::kMaxThreads));
  app.add_option("--seed", seed, "accepted for symmetry with the other tools")
      ->check(tools::integer_in(0, tools::kMaxSeed));
  app.footer("Exit codes: 0 ok, 1 internal error, 2 bad input (nothing written).");

  return tools::run_tool(app, argc, argv, [&]() -> int {
    Config cfg = config_path.empty() ? default_config()
                                     : parse_config(read_json_file(config_path), config_path);
    if (!vehicle_arg.empty()) apply_vehicle_argument(cfg.mission, vehicle_arg);
    const tools::LinearizeJob job =
        tools::linearize_job(cfg, config_path, controller, scenario, gains_path);
    const Mission& m = job.mission;
    HoverPoint at;
    {
      std::stringstream ss(hover);
      std::vector<double> v;
      for (std::string part; std::getline(ss, part, ',');) {
        char* end = nullptr;
        const double x = std::strtod(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(x))
          throw InputError("--hover: \"" + hover + "\": expected four numbers x,y,z,psi");
        v.push_back(x);
      }
      if (v.size() != 4) throw InputError("--hover: \"" + hover + "\": expected x,y,z,psi");
      at = {v[0], v[1], v[2], v[3]};
    }
    const NamedGains gains = mission_gains(m);
    AnalysisOptions ao;
    ao.sampled_data = sampled;
    const LoopAnalysis a = analyze_mission(m, job.plant, gains, at, ao);
    const std::string report = linearize_report(m, gains, at, a).dump(2) + "\n";
    AtomicOutputs outputs;
    if (!out_path.empty()) outputs.add(out_path, report);
    outputs.commit();
    if (out_path.empty()) std::cout << report;
    std::string summary;
    char buf[160];
    for (const BrokenLoop& b : a.loops) {
      std::snprintf(buf, sizeof buf, " %s PM %.1f°", std::string(loop_name(b.point)).c_str(),
                    b.margins.phase_margin_deg);
      summary += buf;
    }
    std::fprintf(stderr, "quadtune-linearize: closed loop %s (largest Re λ = %.4g 1/s);%s%s%s\n",
                 a.stable ? "stable" : "UNSTABLE", a.eigenvalues.front().real(), summary.c_str(),
                 out_path.empty() ? "" : " -> ", out_path.c_str());
    return tools::kExitOk;
  });
}
