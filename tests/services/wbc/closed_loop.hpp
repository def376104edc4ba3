// Helpers of the closed-loop tests: read a plant run's summary and its CSV log.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace stride::wbc::testing {

struct RunLog {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column '" << name << "' in the run log";
    return 0;
  }
};

inline RunLog readCsv(const std::string& path) {
  RunLog log;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return log;
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) log.columns.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) row.push_back(std::stod(c));
    log.rows.push_back(std::move(row));
  }
  return log;
}

inline nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// Largest horizontal distance of the base from where it started (m).
inline double maxBaseDrift(const RunLog& log, const std::string& x_col, const std::string& y_col) {
  if (log.rows.empty()) return 1e9;
  const int ix = log.column(x_col), iy = log.column(y_col);
  const double x0 = log.rows.front()[ix], y0 = log.rows.front()[iy];
  double worst = 0.0;
  for (const auto& r : log.rows) worst = std::max(worst, std::hypot(r[ix] - x0, r[iy] - y0));
  return worst;
}

}  // namespace stride::wbc::testing
