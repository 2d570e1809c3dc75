// Gain tuning as a TuningProblem: the free gains of a controller as variables
// z in [0, 1], by default g = lower + z² (upper − lower) — a square-root scale, so that a step
// in z changes a small gain (Table 3.3's x.kp is 3.5 % of its range) by a similar fraction as a
// large one, and zero stays reachable (measured: BOBYQA on aerodrome reaches J 1.08 in 400
// evaluations, against 1.29 on the linear scale). Its derivative vanishes at a zero gain, so a
// gradient back end would never move an integral gain off 0: for those the linear scale
// g = lower + z (upper − lower) is used (VariableScale) — against the cost of every scenario s, A_p
// J(s, p), aggregated (mean or worst, RobustOptions) over the plants p: the nominal one and the
// samples. The scenarios are then combined (ScenarioAggregate):
//   plain:      J = Σ_s w_s A_s                       (one scenario: today's J, in its units)
//   normalised: r_s = A_s / A_s(start), J = Σ_s w_s r_s / Σ_s w_s (mean) or max_s w_s r_s (worst),
// so that J = 1 at the start and no mission dominates because its errors are larger.
//
// Gradients are exact for every quadrotor law: the whole simulation runs in ceres::Jet with one
// derivative per free gain (DESIGN principle 1); a law without a Jet form would fall back to
// central differences of the scaled variables — exact_gradient() says which. Cases (scenario ×
// plant) and batch candidates run in parallel with OpenMP, and over MPI ranks when distributed
// (tune/flight_exchange.hpp); every sum is taken in a fixed order, so results do not depend on
// the thread or rank count.
//
//   GainTuningOptions o;                       // thesis vehicle, PID, aerodrome
//   o.scenarios = {{builtin_scenario("aerodrome").value(), 1.0}};
//   GainProblem problem(o);
//   OptimizerResult r = optimize(problem, OptimizerOptions{}, RunControl{});
//   NamedGains tuned = problem.gains_at(r.best_x.data());
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "quadtune/sim/ensemble_mission.hpp"
#include "quadtune/sim/mission.hpp"
#include "quadtune/tune/cost_terms.hpp"
#include "quadtune/tune/flight_exchange.hpp"
#include "quadtune/tune/margin_constraints.hpp"
#include "quadtune/tune/plant_sampling.hpp"
#include "quadtune/tune/problem.hpp"
#include "quadtune/tune/validation.hpp"

namespace quadtune {

struct TuningScenario {
  Scenario scenario;
  double weight = 1.0;
};

struct GainBound {
  std::string name;
  double lower = 0.0, upper = 0.0;
};

// Where one case's residual samples go and how they are weighed (least-squares form).
struct ResidualLayout {
  int every_steps = 50;                          // one sample every this many integration steps
  int rows = 0;                                  // samples of the case
  int per_row = 4;                               // x, y, z, ψ (z, ψ in attitude mode)
  double position_scale = 0.0, yaw_scale = 0.0;  // √(weight Δ / T) per component
  double failed_position_error_m = 100.0;        // what an unflown sample counts as
};

enum class VariableScale { kSquareRoot, kLinear };

// How the scenario costs are combined. kAuto normalises by the start when there is more than
// one scenario, and adds them plainly when there is one.
enum class ScenarioScaling { kAuto, kStart, kNone };

struct GainTuningOptions {
  Mission base;  // vehicle, controller, starting gains (base.gains over the defaults), simulation
  std::vector<TuningScenario> scenarios;  // quadrotor scenarios, at least one
  std::vector<std::string> free;          // gains the tuner may move; empty: all with lower < upper
  std::vector<GainBound> bounds;          // replace the default bounds of these gains
  CostWeights weights;
  RobustOptions robust;
  ScenarioScaling scaling = ScenarioScaling::kAuto;
  VariableScale variable_scale = VariableScale::kSquareRoot;
  // Over the scenarios: the worst relative cost by default, so that no training mission is
  // traded for another (J < 1 means every scenario improved on its start).
  RobustAggregate scenario_aggregate = RobustAggregate::kWorst;
  // Constraints on the worst case over every scenario and plant; names from
  // constraint_quantities().
  std::vector<ConstraintSpec> constraints;
  double residual_interval_s = 0.05;  // least-squares form: one error sample per interval
};

// Names a time-domain constraint may take: "max_tilt_deg", "saturation_fraction",
// "final_position_error_m", "position_rms_m", "yaw_rms_rad" (worst over every case); margin
// constraints (tune/margin_constraints.hpp) hold on the worst plant at hover.
const std::vector<std::string>& constraint_quantities();

// True when the options describe a problem (names exist, bounds are ordered and hold the start,
// scenarios are quadrotor scenarios the controller flies, weights finite and >= 0); otherwise
// false with the reason.
bool validate(const GainTuningOptions& o, std::string* why);

// One scenario on one plant, as flown at a point.
struct CaseResult {
  size_t scenario = 0, plant = 0;
  double cost = 0.0;  // J of the case (failure penalty if failed)
  bool failed = false;
  double failure_time_s = -1.0;
  CostTerms<double> terms;
  double position_rms_m = 0.0, yaw_rms_rad = 0.0, final_position_error_m = 0.0;
};

struct GainEvaluation {
  double cost = 0.0;
  std::vector<CaseResult> cases;  // scenario-major: s * plants + p
  std::vector<double> scenario_mean, scenario_worst;
  std::vector<double> scenario_relative;  // A_s / A_s(start) (1 without normalisation: A_s)
  std::vector<double> constraints;        // worst case of each constraint quantity
  int failures = 0;
};

class GainProblem : public TuningProblem {
 public:
  explicit GainProblem(GainTuningOptions o);  // o must validate()

  int dimension() const override { return static_cast<int>(free_.size()); }
  std::vector<double> lower() const override { return std::vector<double>(free_.size(), 0.0); }
  std::vector<double> upper() const override { return std::vector<double>(free_.size(), 1.0); }
  std::vector<double> start() const override { return start_; }
  double cost(const double* z, double* gradient) override;
  void cost_batch(const std::vector<std::vector<double>>& zs, std::vector<double>* out) override;
  void evaluate_batch(const std::vector<std::vector<double>>& zs, std::vector<double>* costs,
                      std::vector<double>* constraints) override;
  int num_residuals() const override { return num_residuals_; }
  void residuals(const double* z, double* r, double* jacobian) override;
  const std::vector<ConstraintSpec>& constraints() const override { return options_.constraints; }
  void constraint_values(const double* z, double* c, double* jacobian) override;
  bool exact_gradient() const override {
    return law_of(options_.base.controller.kind, ScenarioKind::kQuadrotor).jet_gradient;
  }

  // Everything about one point (double, no derivatives).
  GainEvaluation evaluate(const double* z);
  // The full gain set at z (fixed gains at their start values).
  NamedGains gains_at(const double* z) const;
  NamedGains start_gains() const { return gains_; }
  const std::vector<std::string>& free_names() const { return free_names_; }
  const std::vector<PlantSample>& plants() const { return plants_; }
  const GainTuningOptions& options() const { return options_; }
  // True when the scenario costs are divided by their start values; scale(s) is A_s(start).
  bool normalised() const { return normalised_; }
  double scenario_scale(size_t s) const { return scenario_scale_[s]; }
  // Scaled variables of a gain set.
  std::vector<double> variables_of(const NamedGains& g) const;

  // Spreads every later evaluation's flights over the processes of `x` (not owned; nullptr:
  // this process alone). Rank 0 then optimizes as usual; every other rank calls serve(), which
  // flies its share of each evaluation rank 0 asks for, until rank 0 calls release() (also
  // called by the destructor of rank 0's problem).
  void distribute(FlightExchange* x) { exchange_ = x; }
  void serve();
  void release();

  // The validation of tuned gains (validation.hpp) on scenarios set alike on every rank: the
  // start's gains and those at z, flown on the base mission over the problem's plants. Called on
  // rank 0, it has every rank fly its share (until release()); the result is rank 0's.
  void set_validation(std::vector<Scenario> scenarios, ValidationOptions o);
  std::vector<ScenarioValidation> validate(const double* z);
  ~GainProblem() override;

 private:
  // One case at one point: its result, constraint quantities and residuals, with their
  // derivatives d/dz (n per value) when they were asked for.
  struct CaseOutput {
    CaseResult result;
    std::array<double, 5> q{};  // constraint_quantities() order
    std::vector<double> grad, q_grad, r, r_jac;
  };
  CaseOutput fly(size_t i, const double* z, bool derivatives, bool residuals) const;
  // The flights `group` (of one scenario: candidates × plants) at their points in the lanes of
  // one ensemble flight, in double without residuals; at most kEnsembleGroup of them.
  void fly_lane_group(const std::vector<size_t>& group, const std::vector<std::vector<double>>& zs,
                      CaseOutput* out) const;
  // True when the cases at a point fly in lane groups (lane_group_of).
  bool flies_ensembles(bool derivatives, bool residuals) const;
  // The lane group of flight k of an evaluation at `points` points: the flights of one scenario
  // taken point-major (point, plant) in blocks of kEnsembleGroup, so that candidates share
  // ensembles as plants do. A fixed function of k: results depend on neither threads nor ranks.
  size_t lane_group_of(size_t k, size_t points) const {
    constexpr size_t G = kEnsembleGroup;
    const size_t P = plants_.size(), C = cases_.size(), c = k % C;
    const size_t blocks = (points * P + G - 1) / G;
    return c / P * blocks + (k / C * P + c % P) / G;
  }
  // Every case at every point, in parallel (point-major); derivatives only on the Jet path.
  // `batch`: a flight alone in its lane group flies in lanes too, so that a candidate's figures
  // are the same bits whatever it is evaluated with (otherwise it flies the scalar kernel, to
  // 1e-13 the same). Distributed: rank 0 hands the job to every rank and gathers their parts.
  // `margins` (if not null): each point's plant_margins too, analysed in the flights' schedule
  // (distributed: in the same job, spread over the ranks).
  using PlantMargins = std::vector<std::vector<double>>;  // [plant][constraint]
  std::vector<CaseOutput> fly_all(const std::vector<std::vector<double>>& zs, bool derivatives,
                                  bool residuals, bool batch = false,
                                  std::vector<PlantMargins>* margins = nullptr) const;
  // The flights k of fly_all with owner[k] == rank (owner nullptr: all; the others left empty),
  // and, when `margins` is not null, the margins of every point on every plant (with owner:
  // those of analyses_of this rank; the others left empty).
  std::vector<CaseOutput> fly_share(const std::vector<std::vector<double>>& zs, bool derivatives,
                                    bool residuals, bool batch, const std::vector<int>* owner,
                                    int rank, std::vector<PlantMargins>* margins = nullptr) const;
  // Each plant's margin-constraint values at z (NaN for the other constraints), spread over the
  // ranks when distributed.
  PlantMargins plant_margins(const double* z) const;
  // Plant p's margin-constraint values at z (NaN for the other constraints).
  std::vector<double> plant_margin_values(const double* z, size_t p) const;
  bool distributed() const { return exchange_ && exchange_->size() > 1 && !released_; }
  // The margin constraints' values (worst plant) from each plant's values.
  std::vector<double> worst_margins(const std::vector<std::vector<double>>& plant) const;
  // Which rank flies each flight of an evaluation at `points` points (case_distribution.cpp).
  std::vector<int> assign_flights(size_t points) const;
  // The margin analyses at hover of `points` points that rank `rank` of `ranks` runs, in
  // order: analysis a (point-major: point a / plants, plant a % plants) for a ≡ rank mod ranks.
  // The analyses are short and alike, so they go in turn rather than by predicted cost.
  std::vector<size_t> analyses_of(size_t points, size_t rank, size_t ranks) const {
    std::vector<size_t> out;
    for (size_t a = rank; a < points * plants_.size(); a += ranks) out.push_back(a);
    return out;
  }
  FlightExchange* exchange_ = nullptr;
  bool released_ = false;
  std::vector<Scenario> validation_;
  ValidationOptions validation_options_;
  mutable std::vector<double> case_cost_s_;  // simulated seconds each case flew last time
  void aggregate(const CaseOutput* cases, size_t n_cases, GainEvaluation* e,
                 std::vector<double>* grad, std::vector<double>* constraint_jac) const;
  // Makes sure the values (and derivatives, residuals) at z are in the cache.
  void ensure(const double* z, bool derivatives, bool residuals);
  // analyze(z, plant); `limits_only`: only what the margin limits read (no disk margins unless
  // a limit reads one), the same bits for every quantity it does compute.
  LoopAnalysis analyze(const double* z, size_t plant, bool limits_only) const;

 public:
  // The linear analysis of the gains at z on plant p (scenario 0's perturbation of it), and the
  // margin constraints' values (worst plant; NaN for the other constraints).
  LoopAnalysis analyze(const double* z, size_t plant = 0) const;
  std::vector<double> margin_values(const double* z);

 private:
  std::vector<bool> margin_constraint_;
  std::vector<MarginQuantity> margin_quantity_;
  bool needs_multiloop_ = false;
  bool needs_disk_margin_ = false;  // a limit reads a loop's disk margin
  std::vector<double> margin_at_, margin_cache_;
  bool margin_cache_valid_ = false;
  void cache_margins(const double* z, std::vector<double> values);
  bool has_margin_constraints() const {
    return std::find(margin_constraint_.begin(), margin_constraint_.end(), true) !=
           margin_constraint_.end();
  }

  GainTuningOptions options_;
  bool square_root_ = true;  // variable_scale
  NamedGains gains_;         // start values and bounds (overrides applied)
  std::vector<size_t> free_;
  std::vector<std::string> free_names_;
  std::vector<double> start_;
  std::vector<PlantSample> plants_;
  bool normalised_ = false;
  std::vector<double> scenario_scale_;  // A_s at the start, or 1
  std::vector<Mission> cases_;          // scenario-major: s * plants + p
  std::vector<ResidualLayout> layouts_;
  std::vector<int> residual_offset_;
  int num_residuals_ = 0;

  // The last point flown and what was computed there.
  std::vector<double> at_;
  bool have_values_ = false, have_derivatives_ = false, have_residuals_ = false,
       have_residual_jacobian_ = false;
  GainEvaluation eval_;
  std::vector<double> grad_, constraint_jac_, r_, rj_;
};

}  // namespace quadtune
