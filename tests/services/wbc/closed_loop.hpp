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

/// Largest horizontal distance (m) of the base from where it was at sim time `from_s`, over the
/// rows after it. The standing reference first moves the CoM over the centre of the support
/// polygon (about 2.5 cm back from the nominal posture); drift is what happens after that.
inline double maxBaseDrift(const RunLog& log, const std::string& x_col, const std::string& y_col,
                           double from_s = 0.0) {
  if (log.rows.empty()) return 1e9;
  const int it = log.column("time"), ix = log.column(x_col), iy = log.column(y_col);
  std::size_t first = 0;
  while (first + 1 < log.rows.size() && log.rows[first][it] < from_s) ++first;
  const double x0 = log.rows[first][ix], y0 = log.rows[first][iy];
  double worst = 0.0;
  for (std::size_t i = first; i < log.rows.size(); ++i)
    worst = std::max(worst, std::hypot(log.rows[i][ix] - x0, log.rows[i][iy] - y0));
  return worst;
}

}  // namespace stride::wbc::testing
