#pragma once
// Reading what a run leaves behind (track.csv, events.csv, local_map.csv) in end-to-end tests.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace devre::test {

// A file's bytes, whole ("" if it cannot be read).
inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  if (in) bytes << in.rdbuf();
  return bytes.str();
}

// The first `columns` numbers of every data row of a CSV file (an empty field is NaN); rows with
// fewer are skipped. The header row is skipped.
inline std::vector<std::vector<double>> read_numbers(const std::filesystem::path& file, std::size_t columns) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    std::string f;
    while (row.size() < columns && std::getline(s, f, ',')) row.push_back(f.empty() ? std::nan("") : std::stod(f));
    if (row.size() == columns) rows.push_back(row);
  }
  return rows;
}

// The rows of events.csv (t_s, kind, task, text) whose kind is `kind`: the task of each, in order.
inline std::vector<std::string> tasks_with_event(const std::filesystem::path& events_csv, int kind) {
  std::ifstream events(events_csv);
  std::string line;
  std::getline(events, line);
  std::vector<std::string> tasks;
  while (std::getline(events, line)) {
    const auto c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.find(',', c2 + 1);
    if (c1 == std::string::npos || c2 == std::string::npos || c3 == std::string::npos) continue;
    if (std::stoi(line.substr(c1 + 1, c2 - c1 - 1)) == kind) tasks.push_back(line.substr(c2 + 1, c3 - c2 - 1));
  }
  return tasks;
}

}  // namespace devre::test
