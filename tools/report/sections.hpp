// One report section per input file, by its schema.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "document.hpp"
#include "quadtune/io/report_readers.hpp"

namespace quadtune::report {

using Csv = TrajectoryCsvView;

// Reads a trajectory CSV file (read_trajectory_csv); InputError names the file and line.
Csv read_csv(const std::string& path);

void add_sim(Document& d, const nlohmann::ordered_json& sim, const std::string& file,
             const Csv* traj, const std::string& stem);
void add_trajectory(Document& d, const Csv& traj, const SimReportView* sim,
                    const std::string& stem);
void add_tune(Document& d, const nlohmann::ordered_json& tune, const std::string& file,
              const std::string& stem);
void add_linearize(Document& d, const nlohmann::ordered_json& lin, const std::string& file,
                   const std::string& stem);
void add_comparison(Document& d, const nlohmann::ordered_json& cmp, const std::string& file,
                    const std::string& stem);

}  // namespace quadtune::report
