// The robust-sampling spreads on the command line, shared by quadtune-tune and quadtune-bench:
// --mass --inertia --drag --lift --rotor --weak-motor, each a fraction in [0, 1).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "quadtune/io/input_error.hpp"
#include "quadtune/tune/plant_sampling.hpp"

namespace quadtune::tools {

class RobustSpreadArgs {
 public:
  void add_to(CLI::App& app) {
    opts_[0] = app.add_option("--mass", v_[0], "robust spread of the mass (default 0.2 = ±20 %)");
    opts_[1] = app.add_option("--inertia", v_[1], "robust spread of Ix, Iy, Iz (default 0.2)");
    opts_[2] = app.add_option("--drag", v_[2], "robust spread of Kfax ... Kfdz (default 0.3)");
    opts_[3] =
        app.add_option("--lift", v_[3], "robust spread of the lift coefficient (default 0.1)");
    opts_[4] =
        app.add_option("--rotor", v_[4], "robust spread of C_D and the motor gain b (default 0.1)");
    opts_[5] =
        app.add_option("--weak-motor", v_[5],
                       "robust: one motor per sample delivers 1 − this of its voltage (default 0)");
  }

  // The spreads given on the command line over r's; InputError for one outside [0, 1).
  void apply(RobustOptions& r) const {
    double* fields[6] = {&r.mass, &r.inertia, &r.drag, &r.lift, &r.rotor, &r.weak_motor};
    const char* flags[6] = {"--mass", "--inertia", "--drag", "--lift", "--rotor", "--weak-motor"};
    for (int i = 0; i < 6; ++i) {
      if (opts_[i] == nullptr || opts_[i]->count() == 0) continue;
      if (!(v_[i] >= 0.0 && v_[i] < 1.0))
        throw InputError(std::string(flags[i]) + ": expected a fraction in [0, 1)");
      *fields[i] = v_[i];
    }
  }

 private:
  double v_[6] = {0, 0, 0, 0, 0, 0};
  CLI::Option* opts_[6] = {};  // a spread is applied only when its flag was given
};

}  // namespace quadtune::tools
