#pragma once
// A campaign's results: one per run (DIR/runs/K/result.json, written when the run ends), and the
// summary made from all of them, in as many forms as its readers want: summary.csv (a row per
// run), summary.json, junit.xml (a test case per run and criterion, for CI systems), report.html
// (each criterion's distribution, every run's track, the failures with the command that re-runs
// each exactly). A summary is always made from the runs' results, so an interrupted campaign, or
// the slices of one run on a cluster, merge into one. No DDS.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign.h"

namespace devre::campaign {

struct RunResult {
  std::uint64_t index = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::string>> values;  // each varied key, as run
  std::vector<std::string> faults;                          // each drawn fault, as YAML
  std::vector<Outcome> outcomes;                            // each criterion, the campaign's order
  int exit_code = 0;                                        // of the run's `devre run`
  std::string error;                                        // why the run itself failed, if it did
  double scenario_s = 0, wall_s = 0;
  std::vector<std::array<double, 4>> track;                 // t_s, x_m, y_m, depth_m (nav/state, ~1 Hz)

  bool passed() const;
  nlohmann::ordered_json to_json() const;
  static RunResult from_json(const nlohmann::json& j);  // throws std::runtime_error
};

struct Summary {
  std::string campaign, campaign_file, scenario;
  std::uint64_t runs = 0;                   // the campaign's, whether or not all have run
  std::vector<std::string> criteria, described;
  std::vector<RunResult> results;           // by index
  std::uint64_t failed() const;
  // Every DIR/runs/*/result.json of a campaign's output directory, with the campaign's criteria.
  // Throws std::runtime_error naming a damaged file.
  static Summary collect(const std::filesystem::path& dir, const Campaign& campaign);
  void write(const std::filesystem::path& dir, const std::string& rerun_command) const;
};

// The pieces, for tests.
std::string to_csv(const Summary& s);
std::string to_junit(const Summary& s);
std::string to_html(const Summary& s, const std::string& rerun_command);

}  // namespace devre::campaign
