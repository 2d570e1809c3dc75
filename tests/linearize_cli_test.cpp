// Issue 5: quadtune-linearize as a user runs it; its exported loop transfers reproduce its
// margins in an independent computation.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "quadtune/linear/margins.hpp"

using namespace quadtune::testing;
namespace fs = std::filesystem;

namespace {
const std::string kLinearize = QUADTUNE_LINEARIZE_BINARY;
const std::string kTune = QUADTUNE_TUNE_BINARY;

Eigen::MatrixXd matrix(const nlohmann::json& rows) {
  const int r = static_cast<int>(rows.size()), c = r > 0 ? static_cast<int>(rows[0].size()) : 0;
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = rows[i][j];
  return m;
}
}  // namespace

TEST_CASE("quadtune-linearize with no arguments reports Table 3.3 at hover", "[cli][linear]") {
  const ScratchDir scratch("linearize-default");
  const fs::path& dir = scratch.path();
  const CommandResult r = run_command(kLinearize, "", dir);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["schema"] == "quadtune.linearize/1");
  CHECK(j["open_loop"]["state_names"].size() == 16);
  CHECK(j["open_loop"]["state_names"][6] == "phi");
  CHECK(j["open_loop"]["input_names"][0] == "V1");
  CHECK(j["open_loop"]["A"].size() == 16);
  CHECK(j["open_loop"]["B"][12].size() == 4);
  CHECK(j["open_loop_ideal_rotors"]["A"].size() == 12);
  CHECK(j["trim"]["rotor_speeds_rad_s"][0].get<double>() == Approx(199.852).epsilon(1e-5));
  CHECK(j["trim"]["voltages"][0].get<double>() == Approx(6.7390).epsilon(1e-4));
  CHECK(j["closed_loop"]["stable"] == false);  // the slow x oscillation of SPEC §4.1
  REQUIRE(j["loops"].size() == 6);
  const char* names[] = {"z", "roll", "pitch", "yaw", "x", "y"};
  const char* points[] = {"U1", "U2", "U3", "U4", "ux", "uy"};
  for (int k = 0; k < 6; ++k) {
    const auto& loop = j["loops"][k];
    INFO(names[k]);
    CHECK(loop["name"] == names[k]);
    CHECK(loop["break_at"] == points[k]);
    // Anyone can check the margins from the exported L(s): here our own margin code on the
    // matrices read back from JSON (python-control's stability_margins on the same A, B, C, D
    // is the outside check a reader can run).
    quadtune::StateSpace L;
    L.A = matrix(loop["loop_transfer"]["A"]);
    L.B = matrix(loop["loop_transfer"]["B"]);
    L.C = matrix(loop["loop_transfer"]["C"]);
    L.D = matrix(loop["loop_transfer"]["D"]);
    const quadtune::LoopMargins m = quadtune::loop_margins(L);
    CHECK(loop["phase_margin_deg"].get<double>() == Approx(m.phase_margin_deg).epsilon(1e-9));
    if (loop["gain_margin_db"].is_null()) {
      CHECK(loop["gain_margin_db_infinite"] == true);
      CHECK(std::isinf(m.gain_margin_db));
    } else {
      CHECK(loop["gain_margin_db"].get<double>() == Approx(m.gain_margin_db).epsilon(1e-9));
    }
  }
  // The x loop broken at ux has a phase margin just below zero: the growing oscillation.
  CHECK(j["loops"][4]["phase_margin_deg"].get<double>() < 0.0);
}

TEST_CASE("quadtune-linearize takes a tune report: tuned gains give a stable closed loop",
          "[cli][linear][long]") {
  const ScratchDir scratch("linearize-tuned");
  const fs::path& dir = scratch.path();
  REQUIRE(run_command(kTune, "--out t.json", dir).exit_code == 0);
  const CommandResult r = run_command(kLinearize, "--gains t.json --out l.json", dir);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(read_text(dir / "l.json"));
  CHECK(j["gains"] == nlohmann::json::parse(read_text(dir / "t.json"))["best"]["gains"]);
  CHECK(j["closed_loop"]["stable"] == true);
  for (const auto& loop : j["loops"]) CHECK(loop["closed_loop_stable"] == true);
  CHECK(j["multiloop_disk_margin"]["alpha_lower_bound"].get<double>() > 0.0);
}

TEST_CASE("quadtune-linearize refuses bad input with exit 2", "[cli][linear]") {
  const ScratchDir scratch("linearize-bad");
  const fs::path& dir = scratch.path();
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--controller lqr", "unknown controller"},
           {"--hover 1,2,3", "expected x,y,z,psi"},
           {"--hover 1,2,x,0", "expected four numbers"},
           {"--scenario mrac-sine", "not a quadrotor scenario"},
           {"--gains nope.json", "nope.json"}}) {
    const CommandResult r = run_command(kLinearize, args + " --out o.json", dir);
    INFO(args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "o.json"));
  }
}

TEST_CASE("quadtune-linearize covers backstepping and adaptive backstepping, continuous or sampled",
          "[cli][linear][sampled]") {
  const ScratchDir scratch("linearize-backstepping");
  const fs::path& dir = scratch.path();
  for (const char* controller : {"backstepping", "adaptive"})
    for (const double T : {0.0, 0.001}) {  // continuous by default; --sampled: over the 1 ms period
      const std::string args = std::string("--controller ") + controller +
                               (T > 0.0 ? " --sampled" : "") + " --out l.json";
      const CommandResult r = run_command(kLinearize, args, dir);
      INFO(args << ": " << r.err);
      REQUIRE(r.exit_code == 0);
      const auto j = nlohmann::json::parse(read_text(dir / "l.json"));
      CHECK(j["controller"] == controller);
      CHECK(j["closed_loop"]["sample_time_s"] == T);
      CHECK(j["closed_loop"]["stable"] == true);  // the SPEC §4.2 defaults are stable at hover
      REQUIRE(j["loops"].size() == 6);
      for (const auto& loop : j["loops"]) {
        quadtune::StateSpace L;
        L.A = matrix(loop["loop_transfer"]["A"]);
        L.B = matrix(loop["loop_transfer"]["B"]);
        L.C = matrix(loop["loop_transfer"]["C"]);
        L.D = matrix(loop["loop_transfer"]["D"]);
        L.sample_time_s = loop["loop_transfer"]["sample_time_s"];
        CHECK(L.sample_time_s == T);
        const quadtune::LoopMargins m = quadtune::loop_margins(L);
        CHECK(loop["phase_margin_deg"].get<double>() == Approx(m.phase_margin_deg).epsilon(1e-9));
        CHECK(loop["closed_loop_stable"] == true);
        CHECK(m.phase_margin_deg > 30.0);
      }
    }
}
