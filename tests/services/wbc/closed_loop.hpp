// Helpers of the closed-loop tests: read a plant run's summary and its CSV log.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "stride/test_support/run_log.hpp"

namespace stride::wbc::testing {

// The run log and summary readers are tests/support's (one CSV parser, one JSON reader).
using test_support::readCsv;
using test_support::readJson;

/// Largest horizontal distance (m) of the base from where it was at sim time `from_s`, over the
/// rows after it. The standing reference first moves the CoM over the centre of the support
/// polygon (about 2.5 cm back from the nominal posture); drift is what happens after that.
inline double maxBaseDrift(const test_support::CsvTable& log, const std::string& x_col,
                           const std::string& y_col, double from_s = 0.0) {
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
