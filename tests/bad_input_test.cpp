// Issue 12: a corpus of hostile inputs, each with the exit code and a fragment of the one-line
// message it must give, run against the tools. None may crash, hang or write an output file.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "cli_support.hpp"

using namespace quadtune::testing;
namespace fs = std::filesystem;

namespace {

struct BadInput {
  std::string tool, args, message;
};

std::string deep_arrays(int levels) {
  return std::string(static_cast<size_t>(levels), '[') +
         std::string(static_cast<size_t>(levels), ']');
}

}  // namespace

TEST_CASE("Hostile inputs exit 2 with one message that names the place, and write nothing",
          "[cli][bad-input]") {
  const ScratchDir scratch("bad-input-corpus");
  const fs::path& dir = scratch.path();
  // A config nested 100 000 deep once overflowed the stack while the error was printed.
  write_text(dir / "deep.json", "{\"vehicle\": " + deep_arrays(100000) + "}");
  write_text(dir / "deep-report.json", deep_arrays(70));
  write_text(dir / "dup.json", R"({"vehicle": {"mass": -1, "mass": 0.5}})");
  write_text(dir / "dup-nested.json", R"({"tuning": {"weights": {"effort": 1, "effort": 2}}})");
  write_text(dir / "dt-tiny.json", R"({"simulation": {"dt_s": 1e-9}})");
  write_text(dir / "dt-denormal.json", R"({"simulation": {"dt_s": 1e-300}})");
  write_text(
      dir / "long-run.json",
      R"({"simulation": {"dt_s": 1e-5}, "scenario": {"base": "aerodrome", "duration_s": 1000}})");
  write_text(dir / "evals.json", R"({"tuning": {"max_evals": 100000000}})");
  write_text(dir / "empty-d.json",
             R"({"schema": "quadtune.linearize/1", "law": "cascade-pid", "closed_loop":
                {"stable": true, "eigenvalues": [[-1, 0]], "damping_ratios": [1]},
                "loops": [{"name": "x", "break_at": "ux", "gain_margin_db": 6,
                "phase_crossover_rad_s": 1, "phase_margin_deg": 40, "gain_crossover_rad_s": 1,
                "delay_margin_s": 1, "disk_margin_alpha": 0.5, "loop_transfer":
                {"A": [[-1]], "B": [[1]], "C": [[1]], "D": []}}]})");
  write_text(dir / "word.json", R"({"vehicle": {"mass": "heavy"}})");
  write_text(dir / "slow-rotor.json", R"({"base": "x500", "motor": {"time_constant_up_s": 5}})");
  write_text(dir / "fast-rotor.json", R"({"base": "x500", "motor": {"max_speed_rad_s": 1e6}})");
  write_text(dir / "jet-rotor.json", R"({"motor": {"model": "jet"}})");
  write_text(dir / "flat-layout.json",
             R"({"layout": {"rotors": [{"x_m": 0.2, "y_m": 0, "yaw_sign": 1},
                {"x_m": 0.2, "y_m": 0, "yaw_sign": -1}, {"x_m": -0.2, "y_m": 0, "yaw_sign": 1},
                {"x_m": -0.2, "y_m": 0, "yaw_sign": -1}]}})");
  write_text(dir / "nan.json", R"({"vehicle": {"mass": NaN}})");
  write_text(dir / "overflow.json", R"({"vehicle": {"mass": 1e400}})");
  write_text(dir / "negative-inertia.json", R"({"vehicle": {"Ix": -1}})");
  write_text(dir / "zero-voltage.json", R"({"vehicle": {"motor": {"max_voltage": 0}}})");
  write_text(dir / "noisy.json",
             R"({"vehicle": {"base": "x500", "sensing": {"gyro_noise_density": -1}}})");
  write_text(dir / "late.json", R"({"vehicle": {"sensing": {"motor_delay_s": 2}}})");
  write_text(dir / "nyquist.json", R"({"vehicle": {"sensing": {"gyro_cutoff_hz": 600}}})");
  write_text(dir / "sensing-key.json", R"({"vehicle": {"sensing": {"gyro_cutof_hz": 30}}})");
  write_text(dir / "fast-filter.json", R"({"base": "x500", "sensing": {"dterm_cutoff_hz": 800}})");
  write_text(dir / "period.json", R"({"simulation": {"controller_period_steps": 1000000000000}})");
  write_text(dir / "log.json", R"({"simulation": {"log_every_steps": -1}})");
  write_text(dir / "duration.json", R"({"scenario": {"base": "helix", "duration_s": -5}})");
  write_text(dir / "too-long.json", R"({"scenario": {"base": "helix", "duration_s": 1e6}})");
  write_text(dir / "no-scenarios.json", R"({"scenarios": []})");
  write_text(dir / "negative-gain.json", R"({"gains": {"x.kp": -1}})");
  write_text(dir / "unknown-gain.json", R"({"gains": {"x.kq": 1}})");
  write_text(dir / "schema.json", R"({"schema": "quadtune.config/9"})");
  write_text(dir / "array.json", "[]");
  write_text(dir / "empty.json", "");
  write_text(dir / "zero-evals.json", R"({"tuning": {"max_evals": 0}})");
  write_text(dir / "negative-seed.json", R"({"tuning": {"seed": -1}})");
  write_text(dir / "negative-weight.json", R"({"tuning": {"weights": {"effort": -1}}})");
  write_text(dir / "weight-name.json", R"({"tuning": {"scenario_weights": {"nowhere": 1}}})");
  write_text(dir / "fractional.json", R"({"tuning": {"robust": {"samples": 1.5}}})");
  write_text(dir / "nan-bound.json", R"({"tuning": {"constraints": ["max_tilt_deg<=nan"]}})");
  write_text(dir / "no-free.json", R"({"tuning": {"free": []}})");
  write_text(dir / "empty-free.json", R"({"tuning": {"free": ["x.kp", ""]}})");
  write_text(dir / "twice-free.json", R"({"tuning": {"free": ["x.kp", "x.kp"]}})");
  write_text(dir / "residual.json", R"({"tuning": {"residual_interval_s": 1e-9}})");
  write_text(dir / "aggregate.json", R"({"tuning": {"aggregate": "median"}})");
  write_text(dir / "normalize.json", R"({"tuning": {"normalize": "sometimes"}})");
  write_text(dir / "validate-unknown.json", R"({"tuning": {"validate": ["nowhere"]}})");
  write_text(dir / "huge-robust.json",
             R"({"scenarios": ["aerodrome", "helix", "adaptive-yaw"],
                "tuning": {"robust": {"samples": 100000}}})");
  write_text(dir / "bad.csv", "t,x\n1,2,3\n");
  write_text(dir / "no-rows.csv", "t,x\n");
  write_text(dir / "nan.csv", "t,x\n0,1e\n");
  {  // The adaptive fixture's trajectory paired with a report of a law without estimates.
    nlohmann::ordered_json other = nlohmann::ordered_json::parse(
        read_text(fs::path(QUADTUNE_FIXTURES_DIR) / "report" / "sim.json"));
    other["law"] = "cascade-pid";
    other.erase("estimates");
    write_text(dir / "pid-run.json", other.dump());
    fs::copy_file(fs::path(QUADTUNE_FIXTURES_DIR) / "report" / "sim.csv", dir / "pid-run.csv",
                  fs::copy_options::overwrite_existing);
  }
  write_text(dir / "sim-only-schema.json", R"({"schema": "quadtune.sim/1"})");
  write_text(dir / "unknown-kind.json", R"({"schema": "quadtune.unknown/1"})");
  fs::create_directories(dir / "a-directory");
  // Legal in form, extreme in size or value.
  write_text(dir / "pulse.json",
             R"({"scenario": {"name": "p", "duration_s": 5, "reference": {"x": 0, "y": 0,
                "psi": 0, "z": {"type": "pulse", "amplitude": 1, "period_s": 1e-9,
                "width_fraction": 0.5}}}})");
  write_text(dir / "pulse-300.json",
             R"({"scenario": {"name": "p", "duration_s": 5, "reference": {"z": {"type": "pulse",
                "period_s": 1e-300}}}})");
  write_text(dir / "huge-sine.json",
             R"({"scenario": {"name": "s", "reference": {"z": {"type": "sine",
                "amplitude": 1e308}}}})");
  write_text(dir / "fast-sine.json",
             R"({"scenario": {"name": "s", "reference": {"z": {"type": "sine",
                "frequency_rad_s": 1e200}}}})");
  write_text(dir / "huge-step.json",
             R"({"scenario": {"name": "s", "reference": {"z": {"type": "piecewise",
                "times_s": [1], "values": [0, 1e300]}}}})");
  write_text(dir / "huge-bounds.json", R"({"tuning": {"bounds": {"x.kp": [-1e308, 1e308]}}})");
  write_text(dir / "zero-weights.json",
             R"({"tuning": {"weights": {"position_itae": 0, "position_ise": 0,
                "position_iae": 0, "yaw_itae": 0, "yaw_ise": 0, "yaw_iae": 0, "effort": 0,
                "saturation": 0, "max_tilt_deg": 0}}})");
  write_text(dir / "huge-weight.json",
             R"({"scenario": "aerodrome", "tuning": {"scenario_weights": {"aerodrome": 1e308}}})");
  write_text(dir / "zero-scenario-weight.json",
             R"({"scenario": "aerodrome", "tuning": {"scenario_weights": {"aerodrome": 0}}})");
  write_text(dir / "just-long.json",
             R"({"scenario": {"base": "aerodrome", "duration_s": 20000.1}})");
  write_text(dir / "config-controller.json", R"({"controller": "pid", "scenario": "mrac-sine"})");
  write_text(dir / "hover.json",
             R"({"scenario": {"name": "hover", "duration_s": 20000, "reference": {"z": 1}}})");
  write_text(dir / "long-name.json",
             "{\"controller\": {\"type\": \"" + std::string(1000000, 'z') + "\"}}");
  write_text(dir / "long-key.json", "{\"" + std::string(1000000, 'k') + "\": 1}");
  // QGroundControl parameter files (io/params_file.hpp).
  write_text(dir / "short.params", "# saved\n1\t1\tMC_ROLL_P\t6.5\n");
  write_text(dir / "word.params", "1\t1\tMC_ROLL_P\tsix\t9\n");
  write_text(dir / "type.params", "1\t1\tMC_ROLL_P\t6.5\t9\n1\t1\tMC_PITCH_P\t6.5\t11\n");
  write_text(dir / "range.params", "1 1 MC_ROLLRATE_P 0.9 9\n");
  write_text(dir / "twice.params", "1 1 MC_ROLL_P 6 9\n1 1 MC_ROLL_P 7 9\n");
  write_text(dir / "int.params", "1 1 MPC_XY_P 1 6\n");
  write_text(dir / "good.params", "1 1 MPC_XY_P 1 9\n");
  fs::create_symlink("/dev/zero", dir / "zero.csv");
  {  // A linearize report whose loop transfer has 501 states: more than a report analyses.
    nlohmann::json big = nlohmann::json::parse(read_text(dir / "empty-d.json"));
    const size_t n = 501;
    nlohmann::json A = nlohmann::json::array(), B = nlohmann::json::array(), C = {{}};
    for (size_t i = 0; i < n; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (size_t k = 0; k < n; ++k) row.push_back(i == k ? -1.0 : 0.0);
      A.push_back(row);
      B.push_back({1.0});
      C[0].push_back(1.0);
    }
    big["loops"][0]["loop_transfer"] = {{"A", A}, {"B", B}, {"C", C}, {"D", {{0.0}}}};
    write_text(dir / "big-loop.json", big.dump());
  }
  const std::string sim = QUADTUNE_SIM_BINARY, tune = QUADTUNE_TUNE_BINARY,
                    bench = QUADTUNE_BENCH_BINARY, report = QUADTUNE_REPORT_BINARY,
                    lin = QUADTUNE_LINEARIZE_BINARY;
  const std::vector<BadInput> cases = {
      {sim, "--config deep.json", "deep.json: /vehicle/0/0/0"},
      {sim, "--vehicle x5000", "--vehicle: unknown vehicle \"x5000\" (expected thesis, x500"},
      {tune, "--vehicle slow-rotor.json",
       "slow-rotor.json: /motor/time_constant_up_s: expected a time constant in (0, 1] s"},
      {sim, "--vehicle fast-rotor.json",
       "fast-rotor.json: /motor/max_speed_rad_s: expected at most 1e5 rad/s"},
      {sim, "--vehicle jet-rotor.json", "jet-rotor.json: /motor/model: unknown rotor model"},
      {sim, "--config noisy.json",
       "noisy.json: /vehicle/sensing/gyro_noise_density: expected a finite number >= 0"},
      {tune, "--config late.json",
       "late.json: /vehicle/sensing/motor_delay_s: expected a number in [0, 1], got 2"},
      {lin, "--config nyquist.json",
       "nyquist.json: /vehicle/sensing: gyro_cutoff_hz 600 Hz is not below the controller's "
       "Nyquist frequency 500 Hz"},
      {sim, "--config sensing-key.json", "/vehicle/sensing/gyro_cutof_hz: unknown key"},
      {sim, "--vehicle fast-filter.json",
       "--vehicle fast-filter.json: /sensing: dterm_cutoff_hz 800 Hz is not below"},
      {bench, "--vehicle fast-filter.json",
       "--vehicle fast-filter.json: /sensing: dterm_cutoff_hz 800 Hz is not below"},
      {lin, "--vehicle flat-layout.json", "flat-layout.json: /layout/rotors: expected"},
      {sim, "--config deep.json", "nested deeper than 64 levels"},
      {tune, "--config deep.json", "nested deeper than 64 levels"},
      {report, "deep-report.json", "nested deeper than 64 levels"},
      {sim, "--config dup.json", "dup.json: /vehicle/mass: duplicate key"},
      {tune, "--config dup-nested.json", "dup-nested.json: /tuning/weights/effort: duplicate key"},
      {sim, "--config dt-tiny.json",
       "dt-tiny.json: /simulation/dt_s: expected a step in [1e-5, 0.1]"},
      {sim, "--config dt-denormal.json", "/simulation/dt_s: expected a step in"},
      {sim, "--config long-run.json",
       "long-run.json: scenario \"aerodrome\": 1000 s at dt_s = 1e-05 s is 100000000 integration "
       "steps per run; the limit is 20000000"},
      {tune, "--config evals.json", "evals.json: /tuning/max_evals: expected at most"},
      {sim, "--config a-directory", "a-directory: is a directory"},
      {report, "a-directory", "a-directory: is a directory"},
      {report, "empty-d.json", "empty-d.json: /loops/0/loop_transfer: inconsistent sizes"},
      {bench, "--samples 2000000", "--samples: expected an integer in [0, 100000]"},
      {tune, "--samples 2000000", "--samples: expected an integer in [0, 100000]"},
      {tune, "--seed -5", "--seed: expected an integer in [0, 9223372036854775807], got -5"},
      {bench, "--seed -5", "--seed: expected an integer in [0, 9223372036854775807]"},
      {tune, "--threads 0", "--threads: expected an integer in [1, 1024]"},
      {tune, "--max-evals 1e3", "--max-evals: expected an integer in [1, 10000000], got \"1e3\""},
      {tune, "--max-time -1", "--max-time: expected a number in [0, 1e+07]"},
      {sim, "--log-every 0", "--log-every: expected an integer in [1, 100000000]"},
      {sim, "--config word.json", "word.json: /vehicle/mass: expected a number"},
      {sim, "--config nan.json", "nan.json: malformed JSON"},
      {sim, "--config overflow.json", "overflow.json: malformed JSON: number overflow"},
      {sim, "--config negative-inertia.json", "/vehicle/Ix: expected a finite number >= 0"},
      {sim, "--config zero-voltage.json", "/vehicle/motor/max_voltage: expected a positive"},
      {sim, "--config period.json", "/simulation/controller_period_steps: expected a positive"},
      {sim, "--config log.json", "/simulation/log_every_steps: expected an integer in [0, 1e8]"},
      {sim, "--config duration.json", "/scenario/duration_s: expected a positive finite"},
      {sim, "--config too-long.json", "/scenario/duration_s: expected at most 1e5 s"},
      {sim, "--config no-scenarios.json", "/scenarios: expected a non-empty array"},
      {sim, "--config negative-gain.json", "/gains/x.kp: expected a finite number >= 0"},
      {sim, "--config unknown-gain.json", "/gains/x.kq: unknown gain for cascade-pid"},
      {sim, "--config schema.json", "/schema: expected \"quadtune.config/1\""},
      {sim, "--config array.json", "array.json: /: expected an object"},
      {sim, "--config empty.json", "empty.json: malformed JSON"},
      {sim, "--config missing.json", "missing.json: cannot open file"},
      {sim, "--scenario nowhere", "unknown scenario \"nowhere\""},
      {sim, "--controller pid --scenario mrac-sine", "--controller"},
      {tune, "--config zero-evals.json", "/tuning/max_evals: expected a positive integer"},
      {tune, "--config negative-seed.json", "/tuning/seed: expected an integer >= 0"},
      {tune, "--config negative-weight.json", "/tuning/weights/effort: expected a finite number"},
      {tune, "--config weight-name.json", "/tuning/scenario_weights/nowhere: no scenario"},
      {tune, "--config fractional.json", "/tuning/robust/samples: expected an integer in"},
      {tune, "--config nan-bound.json", "/tuning/constraints/0: constraint"},
      {tune, "--config no-free.json", "/tuning/free: expected at least one gain name"},
      {tune, "--config empty-free.json", "/tuning/free/1: expected a non-empty string"},
      {tune, "--config twice-free.json", "\"x.kp\" is listed twice"},
      {tune, "--config residual.json", "residual_interval_s must be at least"},
      {report, "no-rows.csv", "no-rows.csv: no rows after the header"},
      {report, "nan.csv", "nan.csv: line 2: bad value \"1e\""},
      {report, "pid-run.json pid-run.csv",
       "pid-run.csv: line 1: column \"Ix_hat\" is an estimate pid-run.json (cascade-pid) does "
       "not have"},
      {tune, "--config aggregate.json",
       "/tuning/aggregate: expected \"mean\" or \"worst\", got \"median\""},
      {tune, "--config normalize.json", "/tuning/normalize: expected"},
      {tune, "--config validate-unknown.json", "/tuning/validate/0"},
      {tune, "--config huge-robust.json",
       "tuning: one evaluation: 3 scenario(s) x 100001 flight(s) each is 1.5e+10 integration "
       "steps; the limit is 1e+10"},
      {bench, "--samples 100000 --scenario aerodrome --scenario helix --scenario adaptive-yaw",
       "the comparison: 3 scenario(s) x 300003 flight(s) each"},
      {tune, "--free ''", "--free: \"\": an empty gain name"},
      {tune, "--free ,", "--free: \",\": an empty gain name"},
      {tune, "--free x.kp,", "an empty gain name"},
      {tune, "--scenario ''", "unknown scenario \"\""},
      {tune, "--max-time nan", "--max-time: expected a number in"},
      {tune, "--optimizer ''", "unknown optimizer"},
      {tune, "--optimizer cmaes+nlopt:GN_CRS2_LM", "\"GN_CRS2_LM\" is not a local NLopt algorithm"},
      {tune, "--optimizer cmaes+ceres", "unknown optimizer \"cmaes+ceres\""},
      {bench, "--controller ''", "--controller: an empty controller name"},
      {bench, "--tuned nowhere.json", "nowhere.json: cannot open file"},
      {bench, "--scenario mrac-sine", "single-state example"},
      {bench, "--runs=maybe", "--runs = maybe"},  // a flag takes no value
      {lin, "--hover 1,2", "--hover: \"1,2\": expected x,y,z,psi"},
      {lin, "--hover a,b,c,d", "expected four numbers"},
      {lin, "--hover nan,0,0,0", "expected four numbers"},
      {report, "nothing.csv", "nothing.csv: cannot open file"},
      {report, "bad.csv", "bad.csv: line 2"},
      {report, "sim-only-schema.json", "sim-only-schema.json: /law: missing"},
      {report, "unknown-kind.json", "/schema: unknown kind"},
      {tune, "--seed 9999999999999999999",
       "--seed: expected an integer in [0, 9223372036854775807], got 9999999999999999999"},
      {bench, "--seed 99999999999999999999999", "--seed: expected an integer in"},
      {sim, "--seed 18446744073709551616", "--seed: expected an integer in"},
      {lin, "--threads 99999999999999999999", "--threads: expected an integer in [1, 1024]"},
      {tune, "--max-evals 9223372036854775808", "--max-evals: expected an integer in"},
      {sim, "--config pulse.json",
       "pulse.json: /scenario/reference/z: 1e+10 steps in 5 s: at most 10000 steps"},
      {sim, "--config pulse-300.json", "/scenario/reference/z: 1e+301 steps in 5 s"},
      {sim, "--config huge-sine.json", "/scenario/reference/z/amplitude: expected at most 1e9"},
      {sim, "--config fast-sine.json", "/reference/z/frequency_rad_s: expected at most 1e5"},
      {sim, "--config huge-step.json", "/scenario/reference/z/values/1: expected at most 1e9"},
      {sim, "--config /dev/zero", "/dev/zero: larger than the 64 MiB input limit"},
      {report, "zero.csv", "zero.csv: larger than the 64 MiB input limit"},
      {report, "big-loop.json",
       "big-loop.json: /loops/0/loop_transfer/A: a loop transfer of 501 states; at most 500"},
      {bench, "--mass -1", "--mass: expected a fraction in [0, 1)"},
      {tune, "--weak-motor -1", "--weak-motor: expected a fraction in [0, 1)"},
      {tune, "--config huge-bounds.json", "/tuning/bounds/x.kp: expected bounds within [0, 1e6]"},
      {tune, "--config zero-weights.json", "/tuning/weights: every cost weight is 0"},
      {tune, "--config huge-weight.json", "/scenario_weights/aerodrome: expected a weight of at"},
      {tune, "--config zero-scenario-weight.json", "/tuning/scenario_weights: every scenario"},
      {sim, "--config just-long.json",
       "just-long.json: scenario \"aerodrome\": 20000.1 s at dt_s = 0.001 s is 20000100 "
       "integration steps per run; the limit is 20000000"},
      {sim, "--config config-controller.json",
       "config-controller.json: /controller: the pid controller cannot fly scenario"},
      {sim, "--config hover.json --trajectory t.csv --log-every 1",
       "gives 2e+07 rows, more than the 1e6 a trajectory may have; use --log-every 20 or more"},
      {sim, "--config long-name.json", "unknown controller \"zzzzzzzzzz"},
      {sim, "--config long-key.json", "unknown key"},
      {tune, "--gains-out no-such-dir/g.json", "no-such-dir/g.json: its directory"},
      {sim, "--controller px4 --gains short.params",
       "short.params:2: expected 5 fields (vehicle-id component-id name value type), got 4"},
      {sim, "--controller px4 --gains word.params",
       "word.params:1: \"MC_ROLL_P\": value \"six\" is not a finite number"},
      {tune, "--controller px4 --gains type.params --export-params e.params",
       "type.params:2: \"MC_PITCH_P\": unknown type code \"11\""},
      {lin, "--controller px4 --gains range.params",
       "range.params:1: \"MC_ROLLRATE_P\": 0.9 lies outside PX4's range [0.01, 0.5]"},
      {sim, "--controller px4 --gains twice.params", "twice.params:2: \"MC_ROLL_P\": listed twice"},
      {sim, "--controller px4 --gains int.params", "int.params:1: \"MPC_XY_P\": PX4 holds it as"},
      {sim, "--gains good.params", "good.params: a .params file holds PX4 parameters"},
      {sim, "--export-params e.params", "--export-params: PX4 parameters are the px4 law's"},
      {tune, "--controller px4 --export-params e.txt", "--export-params: e.txt: expected"},
      {tune, "--constraint 'roll_rate.phase_margin_deg>=30'",
       "constraint roll_rate.phase_margin_deg: the cascade-pid law has no loop roll_rate"},
  };
  for (const BadInput& c : cases) {
    const CommandResult r = run_command(c.tool, c.args + " --out o.json", dir);
    INFO(fs::path(c.tool).filename().string() << " " << c.args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one message
    CHECK(r.err.size() < 400);                                 // a short one
    CHECK_FALSE(fs::exists(dir / "o.json"));
    CHECK_FALSE(fs::exists(dir / "r"));
    CHECK_FALSE(fs::exists(dir / "e.params"));
  }
}

// NLopt's MLSL and augmented-Lagrangian forms need a subsidiary optimizer; without one they
// dereferenced null (exit 139). Each now runs its budget (NLopt's algorithm list).
TEST_CASE("Every NLopt algorithm that needs a subsidiary optimizer runs", "[cli][bad-input]") {
  const ScratchDir scratch("nlopt-subsidiary");
  for (const char* a :
       {"GN_MLSL", "GD_MLSL", "GN_MLSL_LDS", "GD_MLSL_LDS", "G_MLSL", "G_MLSL_LDS", "AUGLAG",
        "AUGLAG_EQ", "LN_AUGLAG", "LD_AUGLAG", "LN_AUGLAG_EQ", "LD_AUGLAG_EQ"}) {
    const CommandResult r =
        run_command(QUADTUNE_TUNE_BINARY,
                    std::string("--scenario aerodrome --limits none --no-validate --max-evals 4 "
                                "--optimizer nlopt:") +
                        a + " --out t.json",
                    scratch.path());
    INFO(a << " -> " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(fs::exists(scratch.path() / "t.json"));
  }
}

// More threads than processors run on the processors (results do not depend on the count).
TEST_CASE("A thread count above the processors is run on the processors", "[cli][bad-input]") {
  const ScratchDir scratch("many-threads");
  const CommandResult r = run_command(
      QUADTUNE_BENCH_BINARY, "--threads 1024 --scenario aerodrome --out c.json", scratch.path());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("--threads 1024: using ") != std::string::npos);
  CHECK(fs::exists(scratch.path() / "c.json"));
}

TEST_CASE("Colliding or impossible output paths are refused before anything is written",
          "[cli][bad-input]") {
  const ScratchDir scratch("bad-output-paths");
  const fs::path& dir = scratch.path();
  write_text(dir / "a-file", "keep me");
  fs::create_directories(dir / "a-dir");
  fs::create_symlink("same.txt", dir / "link.txt");  // dangling: same.txt does not exist yet
  struct Case {
    std::string tool, args, message;
  };
  const std::vector<Case> cases = {
      {QUADTUNE_SIM_BINARY, "--out same.txt --trajectory same.txt", "same.txt: named twice"},
      {QUADTUNE_SIM_BINARY, "--out same.txt --trajectory ./same.txt", "named twice"},
      {QUADTUNE_SIM_BINARY, "--out same.txt --trajectory link.txt", "same.txt: named twice"},
      {QUADTUNE_SIM_BINARY, "--out a-dir", "a-dir: is a directory, not an output file"},
      {QUADTUNE_REPORT_BINARY, "--out a-file", "a-file: exists and is not a directory"},
      {QUADTUNE_TUNE_BINARY,
       "--scenario aerodrome --limits none --max-evals 2 --out t.json --gains-out t.json",
       "t.json: named twice"},
  };
  for (const Case& c : cases) {
    const CommandResult r = run_command(c.tool, c.args, dir);
    INFO(c.args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "same.txt"));
    CHECK_FALSE(fs::exists(dir / "t.json"));
    CHECK(read_text(dir / "a-file") == "keep me");
  }
  // No temporary of any of them remains.
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().rfind(".qt-", 0) != 0);
}

// Issue 12, item 4 (bounded for CI): SIGTERM or SIGINT at spread-out moments while quadtune-sim
// computes and stages a 5 MB trajectory. Every run ends 0 or 130; each output is absent or
// complete (the JSON parses, the CSV ends with a full line); no temporary remains.
TEST_CASE("Signals at any moment leave complete outputs or none, and no temporary",
          "[cli][signals]") {
  const ScratchDir scratch("signal-faults");
  const fs::path& dir = scratch.path();
  const std::string sim = QUADTUNE_SIM_BINARY;
  int interrupted = 0;
  for (int k = 0; k < 12; ++k) {
    fs::remove(dir / "s.json");
    fs::remove(dir / "s.csv");
    const char* signal = k % 2 ? "TERM" : "INT";
    const int delay_ms = 20 + 37 * k;  // 20 ms ... 427 ms: parsing, flying, staging, renaming
    const std::string cmd = "cd '" + dir.string() + "' && ('" + sim +
                            "' --scenario helix --log-every 1 --out s.json --trajectory s.csv"
                            " 2>/dev/null & p=$!; sleep " +
                            std::to_string(delay_ms / 1000.0) + "; kill -" + signal +
                            " $p 2>/dev/null; wait $p; echo $? > rc.txt)";
    REQUIRE(std::system(cmd.c_str()) == 0);
    const std::string rc = read_text(dir / "rc.txt");
    INFO("signal " << signal << " after " << delay_ms << " ms: exit " << rc);
    // 0: finished first; 130: the tool's policy ran. A signal that lands while the process is
    // still starting (before main installs the policy; seen under ASan at 57 ms) ends it by the
    // default action, 128 + 15 for SIGTERM, before any output exists — also acceptable.
    const bool before_main = rc == "143\n" && !fs::exists(dir / "s.json");
    CHECK((rc == "0\n" || rc == "130\n" || before_main));
    interrupted += rc != "0\n" ? 1 : 0;
    // Both outputs appear together or not at all, and complete.
    CHECK(fs::exists(dir / "s.json") == fs::exists(dir / "s.csv"));
    if (fs::exists(dir / "s.json")) {
      CHECK_NOTHROW(nlohmann::json::parse(read_text(dir / "s.json")));
      const std::string csv = read_text(dir / "s.csv");
      CHECK(!csv.empty());
      CHECK(csv.back() == '\n');
    }
    for (const auto& e : fs::directory_iterator(dir))
      CHECK(e.path().filename().string().rfind(".qt-", 0) != 0);
  }
  CHECK(interrupted > 0);  // the schedule did catch runs in flight
}

// Issue 12, item 4 for the other tools (bounded for CI): SIGINT or SIGTERM at spread-out moments
// of a tuning run, a batch comparison and a report. quadtune-tune and quadtune-bench stop at the
// first signal and write what they have, marked interrupted (exit 130); quadtune-report leaves
// (exit 130) with no figure temporaries. Every output present is complete; no temporary remains.
TEST_CASE("Signals during tune, bench and report leave complete outputs and no temporary",
          "[cli][signals]") {
  const ScratchDir scratch("signal-faults-tools");
  const fs::path& dir = scratch.path();
  const std::string tune = QUADTUNE_TUNE_BINARY, bench = QUADTUNE_BENCH_BINARY,
                    report = QUADTUNE_REPORT_BINARY, fixtures = QUADTUNE_FIXTURES_DIR;
  struct Run {
    std::string tool, args, output;
  };
  // The tuning run is long enough (2000 evaluations) that every signal of the schedule lands
  // while it searches, whichever back end is the default.
  const std::vector<Run> runs = {
      {tune, "--scenario helix --limits none --max-evals 2000 --threads 2 --out o.json", "o.json"},
      {bench, "--samples 3 --threads 2 --out o.json", "o.json"},
      {report,
       fixtures + "/report/sim.json " + fixtures + "/report/sim.csv " + fixtures +
           "/report/linearize.json --out rep",
       "rep/index.html"}};
  int interrupted = 0;
  for (const Run& r : runs)
    for (int k = 0; k < 6; ++k) {
      fs::remove_all(dir / "o.json");
      fs::remove_all(dir / "rep");
      const char* signal = k % 2 ? "TERM" : "INT";
      const int delay_ms = 150 + 130 * k;  // 150 ms ... 800 ms: parsing, running, writing
      const std::string cmd = "cd '" + dir.string() + "' && ('" + r.tool + "' " + r.args +
                              " 2>/dev/null & p=$!; sleep " + std::to_string(delay_ms / 1000.0) +
                              "; kill -" + signal + " $p 2>/dev/null; wait $p; echo $? > rc.txt)";
      REQUIRE(std::system(cmd.c_str()) == 0);
      const std::string rc = read_text(dir / "rc.txt");
      INFO(r.tool << ": " << signal << " after " << delay_ms << " ms: exit " << rc);
      const bool before_main = rc == "143\n" && !fs::exists(dir / r.output);
      CHECK((rc == "0\n" || rc == "130\n" || before_main));
      interrupted += rc != "0\n" ? 1 : 0;
      if (fs::exists(dir / r.output)) {
        const std::string text = read_text(dir / r.output);
        if (r.output == "o.json") {
          nlohmann::json j;
          REQUIRE_NOTHROW(j = nlohmann::json::parse(text));
          // What an interrupted tune or bench wrote says so.
          if (rc == "130\n" && r.tool == tune) CHECK(j["termination"]["reason"] == "interrupted");
          if (rc == "130\n" && r.tool == bench) CHECK(j["interrupted"] == true);
        } else {
          CHECK(text.find("</html>") != std::string::npos);
        }
      }
      for (const fs::path& d : {dir, dir / "rep"})
        if (fs::exists(d))
          for (const auto& e : fs::directory_iterator(d))
            CHECK(e.path().filename().string().rfind(".qt-", 0) != 0);
    }
  CHECK(interrupted >= 6);  // the schedule did catch runs in flight
}

// A signal while the tuned gains are verified (here 400 validation scenarios, about 800 flights
// after a 3-evaluation search) stops the verification too: exit 130, the report written and
// marked interrupted, holding fewer validation scenarios than asked.
TEST_CASE("A signal during tune's validation phase is honoured", "[cli][signals]") {
  const ScratchDir scratch("signal-validation");
  const fs::path& dir = scratch.path();
  nlohmann::json config = {{"scenario", "aerodrome"},
                           {"tuning",
                            {{"max_evals", 3},
                             {"limits", "none"},
                             {"validate", std::vector<std::string>(400, "helix-climb")}}}};
  write_text(dir / "many.json", config.dump());
  const std::string cmd = "cd '" + dir.string() + "' && ('" + QUADTUNE_TUNE_BINARY +
                          "' --config many.json --threads 2 --out o.json 2>/dev/null & p=$!; "
                          "sleep 1; kill -INT $p; wait $p; echo $? > rc.txt)";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(read_text(dir / "rc.txt") == "130\n");
  REQUIRE(fs::exists(dir / "o.json"));
  const nlohmann::json j = nlohmann::json::parse(read_text(dir / "o.json"));
  CHECK(j["termination"]["reason"] == "interrupted");
  CHECK(j["validation"].size() < 400);
  for (const auto& e : fs::directory_iterator(dir))
    CHECK(e.path().filename().string().rfind(".qt-", 0) != 0);
}

// Memory bounded by design (docs/robustness.md): every tool on its worst small input — a
// trajectory of the most rows it may log (1e6, streamed) and a report of it, an input file
// without end, a robust tuning, a comparison over sampled plants, a report of every kind — runs
// under a 1 GiB
// address-space limit. Tagged [long]: the sanitizers' shadow memory needs more than that.
TEST_CASE("Every tool runs its worst small input within 1 GiB of address space", "[cli][long]") {
  const ScratchDir scratch("memory-bound");
  const fs::path& dir = scratch.path();
  write_text(dir / "hover.json",
             R"({"scenario": {"name": "hover", "duration_s": 2000, "reference": {"z": 1}}})");
  const std::string fixtures = std::string(QUADTUNE_FIXTURES_DIR) + "/report/";
  struct Case {
    std::string tool, args;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {QUADTUNE_SIM_BINARY, "--config hover.json --trajectory t.csv --log-every 2 --out h.json", 0},
      {QUADTUNE_SIM_BINARY, "--config /dev/zero", 2},
      {QUADTUNE_TUNE_BINARY, "--max-evals 12 --samples 8 --threads 2 --out t.json", 0},
      {QUADTUNE_LINEARIZE_BINARY, "--out l.json", 0},
      {QUADTUNE_BENCH_BINARY, "--samples 4 --threads 2 --out c.json", 0},
      {QUADTUNE_REPORT_BINARY,
       fixtures + "sim.json " + fixtures + "sim.csv " + fixtures + "linearize.json " + fixtures +
           "tune.json " + fixtures + "comparison.json --out rep",
       0},
      // The 1e6-row trajectory just written, streamed: every fifth row kept.
      {QUADTUNE_REPORT_BINARY, "h.json t.csv --out rep-long", 0},
  };
  for (const Case& c : cases) {
    const std::string cmd = "cd '" + dir.string() + "' && (ulimit -v 1048576; '" + c.tool + "' " +
                            c.args + " >/dev/null 2>err.txt; echo $? > rc.txt)";
    REQUIRE(std::system(cmd.c_str()) == 0);
    INFO(c.tool << " " << c.args << " -> " << read_text(dir / "err.txt"));
    CHECK(read_text(dir / "rc.txt") == std::to_string(c.exit_code) + "\n");
  }
  // The streamed trajectory is whole: a header and 1e6 rows (t = 0, 0.002, ..., 2000 s).
  const std::string csv = read_text(dir / "t.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1000002);
}
