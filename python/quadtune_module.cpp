// quadtune._quadtune: the library behind the Python package `quadtune`. Configs cross
// as JSON text (the Python side dumps its dict), reports come back as JSON text, so the configs,
// the reports and the errors are exactly the command-line tools': the same code prepares and
// runs the mission (tools/common). InputError becomes ValueError (file "config" and the JSON
// path in the message). The GIL is released while the kernel runs; OpenMP threads work as in
// the CLI.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <string>

#include "common/mission_args.hpp"
#include "common/tool_main.hpp"
#include "common/tune_job.hpp"
#include "quadtune/io/files.hpp"
#include "quadtune/io/input_error.hpp"
#include "quadtune/io/linearize_report.hpp"
#include "quadtune/io/sim_report.hpp"
#include "quadtune/linear/margins.hpp"

namespace py = pybind11;
using namespace quadtune;

namespace {

constexpr const char* kConfigName = "config";

// The config of a call: the embedded default for None (""), else the dict's JSON text.
Config config_of(const std::string& text) {
  return text.empty() ? default_config()
                      : parse_config(parse_json_text(text, kConfigName), kConfigName);
}

// simulate → (sim report JSON, trajectory column names, trajectory rows x columns).
py::tuple simulate(const std::string& config, int log_every) {
  if (log_every < 0 || log_every > 100'000'000)
    throw InputError("log_every: expected 0 (no trajectory) to 100000000 steps");
  std::string report;
  Trajectory trajectory;
  {
    py::gil_scoped_release release;
    const Config cfg = config_of(config);
    Mission m = tools::sim_mission(cfg, config.empty() ? "" : kConfigName, "", {}, "");
    if (log_every > 0) m.simulation.log_every_steps = log_every;
    const double rows =
        trajectory_rows(m.scenario.duration_s, m.simulation.dt_s, m.simulation.log_every_steps);
    if (rows > kMaxTrajectoryRows)
      throw InputError("log_every: " + std::to_string(m.simulation.log_every_steps) + " logs " +
                       std::to_string(static_cast<long long>(rows)) +
                       " rows, more than the 1e6 a trajectory may have; log less often");
    if (m.scenario.kind == ScenarioKind::kQuadrotor) {
      QuadrotorRun run = run_mission(m);
      report = sim_report(m, run).dump(2);
      trajectory = std::move(run.trajectory);
    } else {
      TrackingRun run = run_tracking_mission(m);
      report = sim_report(m, run).dump(2);
      trajectory = std::move(run.trajectory);
    }
  }
  const size_t rows = trajectory.rows(), cols = trajectory.columns().size();
  py::array_t<double> data({rows, cols});
  auto d = data.mutable_unchecked<2>();
  for (size_t r = 0; r < rows; ++r)
    for (size_t c = 0; c < cols; ++c) d(r, c) = trajectory.at(r, c);
  return py::make_tuple(report, trajectory.columns(), data);
}

// tune → (tune report JSON, interrupted). `progress(evaluations, max_evaluations, best_cost,
// elapsed_s)` is called after each evaluation with the GIL held; it may raise (e.g.
// KeyboardInterrupt) to stop the search, which then returns its best point so far.
py::tuple tune(const std::string& config, const py::object& progress, int threads) {
  if (threads < 1 || threads > tools::kMaxThreads)
    throw InputError("threads: expected 1 to " + std::to_string(tools::kMaxThreads));
  const Config cfg = config_of(config);
  const tools::TuneJob job = tools::prepare_tune(cfg, config.empty() ? "" : kConfigName, {});
  GainProblem tuning(job.problem);
  std::string why;
  if (!check_compatible(job.optimizer, tuning, &why)) throw InputError("tuning.optimizer: " + why);
  std::atomic<bool> interrupted{false};
  py::object pending;  // the exception a callback raised (re-raised unless it was Ctrl-C)
  RunControl control;
  control.interrupt = &interrupted;
  control.on_progress = [&](const Progress& p) {
    if (interrupted.load()) return;
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C in the terminal
      if (!progress.is_none()) progress(p.evaluations, p.max_evaluations, p.best_cost, p.elapsed_s);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_KeyboardInterrupt)) pending = e.value();
      interrupted = true;
    }
  };
  std::string report;
  {
    py::gil_scoped_release release;
    const int previous = omp_get_max_threads();
    omp_set_num_threads(threads);
    const TuneOutcome outcome = tools::run_tune(job, tuning, threads, control);
    omp_set_num_threads(previous);
    report = tune_report(outcome).dump(2);
  }
  if (pending) {
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(pending.ptr())), pending.ptr());
    throw py::error_already_set();
  }
  return py::make_tuple(report, interrupted.load());
}

// linearize → linearize report JSON, as quadtune-linearize --config [--sampled].
std::string linearize(const std::string& config, bool sampled) {
  py::gil_scoped_release release;
  const tools::LinearizeJob job =
      tools::linearize_job(config_of(config), config.empty() ? "" : kConfigName, "", "", "");
  const NamedGains gains = mission_gains(job.mission);
  AnalysisOptions o;
  o.sampled_data = sampled;
  return linearize_report(job.mission, gains, HoverPoint{},
                          analyze_mission(job.mission, job.plant, gains, HoverPoint{}, o))
      .dump(2);
}

Eigen::MatrixXd as_matrix(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                          const char* name) {
  if (a.ndim() > 2) throw InputError(std::string(name) + ": expected a matrix (at most 2-D)");
  const long r = a.ndim() == 0 ? 1 : a.shape(0), c = a.ndim() == 2 ? a.shape(1) : 1;
  Eigen::MatrixXd m(r, c);
  const double* p = a.data();
  for (long i = 0; i < r; ++i)
    for (long k = 0; k < c; ++k) {
      m(i, k) = p[i * c + k];
      if (!std::isfinite(m(i, k))) throw InputError(std::string(name) + ": not finite");
    }
  return m;
}

py::list crossings(const std::vector<Crossing>& v) {
  py::list out;
  for (const Crossing& c : v) out.append(py::make_tuple(c.frequency_rad_s, c.value));
  return out;
}

// margins of any SISO loop L = (A, B, C, D[, dt]): the loop is 1/(1 + L).
py::dict margins(const py::array_t<double, py::array::c_style | py::array::forcecast>& A,
                 const py::array_t<double, py::array::c_style | py::array::forcecast>& B,
                 const py::array_t<double, py::array::c_style | py::array::forcecast>& C,
                 const py::array_t<double, py::array::c_style | py::array::forcecast>& D,
                 double dt) {
  StateSpace L;
  L.A = as_matrix(A, "A");
  L.B = as_matrix(B, "B");
  L.C = as_matrix(C, "C");
  L.D = as_matrix(D, "D");
  if (A.ndim() == 1 && A.shape(0) == 0) L.A.resize(0, 0);
  const long n = L.A.rows();
  if (L.C.rows() != 1 && L.C.cols() == 1 && n != 1) L.C.transposeInPlace();  // a flat C row
  if (L.A.cols() != n || L.B.rows() != n || L.B.cols() != 1 || L.C.rows() != 1 || L.C.cols() != n ||
      L.D.size() != 1)
    throw InputError("margins: expected A n x n, B n x 1, C 1 x n, D 1 x 1 (a SISO loop)");
  if (n > kMaxLoopStates)
    throw InputError("margins: at most " + std::to_string(kMaxLoopStates) + " states, got " +
                     std::to_string(n));
  if (!(dt >= 0.0) || !std::isfinite(dt))
    throw InputError("margins: dt: expected a sample time >= 0 (0 or None: continuous)");
  L.sample_time_s = dt;
  LoopMargins m;
  {
    py::gil_scoped_release release;
    m = loop_margins(L);
  }
  py::dict out;
  out["gain_margin_db"] = m.gain_margin_db;
  out["phase_crossover_rad_s"] = m.phase_crossover_rad_s;
  out["phase_margin_deg"] = m.phase_margin_deg;
  out["gain_crossover_rad_s"] = m.gain_crossover_rad_s;
  out["delay_margin_s"] = m.delay_margin_s;
  out["disk_margin_alpha"] = m.disk.alpha;
  out["disk_gain_range"] = py::make_tuple(m.disk.gain_lower, m.disk.gain_upper);
  out["disk_phase_deg"] = m.disk.phase_deg;
  out["closed_loop_stable"] = m.closed_loop_stable;
  out["gain_margins"] = crossings(m.gain_margins);
  out["phase_margins"] = crossings(m.phase_margins);
  out["delay_margins"] = crossings(m.delay_margins);
  return out;
}

std::string list_gains(const std::string& controller, const std::string& scenario) {
  ControllerKind kind = ControllerKind::kPid;
  if (!parse_controller_name(controller, &kind))
    throw InputError("controller: unknown controller \"" + controller + "\" (expected " +
                     controller_names_help() + ")");
  const std::optional<Scenario> s = builtin_scenario(scenario);
  if (!s) throw InputError("scenario: unknown built-in scenario \"" + scenario + "\"");
  if (!controller_flies(kind, *s))
    throw InputError("controller: the " + controller + " controller cannot fly \"" + scenario +
                     "\"");
  return gain_listing(kind, s->kind).dump();
}

}  // namespace

PYBIND11_MODULE(_quadtune, mod) {
  mod.doc() = "quadtune's library (see the quadtune package for the documented API)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  mod.def("simulate", &simulate, py::arg("config"), py::arg("log_every"));
  mod.def("tune", &tune, py::arg("config"), py::arg("progress"), py::arg("threads"));
  mod.def("linearize", &linearize, py::arg("config"), py::arg("sampled"));
  mod.def("margins", &margins, py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"),
          py::arg("dt"));
  mod.def("list_gains", &list_gains, py::arg("controller"), py::arg("scenario"));
  mod.def("scenarios", &builtin_scenario_names);
  mod.def("max_threads", &omp_get_max_threads);
}
