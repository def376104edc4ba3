// A run folder as the viewer and the plots read it (docs/viewer.md, "Input"): the plant's CSV log
// (required), its JSON summary, the scenario file, and the optional signal files that services
// write beside them (planned footsteps, solver times, deadline-miss events).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace stride::viewer {

/// Bad input (a missing file, a missing column, a field that is not a number). The message is one
/// line naming the file, the row or column, and the value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A CSV file with a header row: columns by name, every cell a double except in the named text
/// columns (e.g. a service name).
class CsvTable {
 public:
  /// Reads `path`; throws InputError ("<file>:<line>: column '<name>' = '<text>': not a number",
  /// or a row with the wrong number of fields). Empty cells and "nan" read as NaN.
  static CsvTable read(const std::string& path, const std::vector<std::string>& text_columns = {});

  const std::string& path() const { return path_; }
  std::size_t rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return names_; }
  bool has(std::string_view column) const;
  /// The whole column; throws InputError naming the file and the column when it is absent.
  const std::vector<double>& col(std::string_view column) const;
  /// The column, or nullptr when the file has none of that name.
  const std::vector<double>* find(std::string_view column) const;
  /// A text column; throws InputError when it is absent.
  const std::vector<std::string>& text(std::string_view column) const;

 private:
  std::string path_;
  std::size_t rows_{0};
  std::vector<std::string> names_;
  std::map<std::string, std::vector<double>, std::less<>> data_;
  std::map<std::string, std::vector<std::string>, std::less<>> text_;
};

/// What a run folder holds. Only `plant_csv` is required.
struct RunFiles {
  std::string dir;
  std::string plant_csv;                // <name>.csv with the plant's header (time, tick, ...)
  std::optional<std::string> summary;   // <name>_summary.json
  std::optional<std::string> scenario;  // --scenario, else a *.yaml in the folder, else the
                                        // summary's "source" when that file exists
  std::optional<std::string> footsteps_planned;  // footsteps_planned.csv
  std::optional<std::string> solver_times;       // solver_times.csv
  std::optional<std::string> deadline_misses;    // deadline_misses.csv
  // the plant's own companions of <name>.csv (plant/src/scenario_run.cpp): the recorded touchdowns
  // with their planned footholds, and the plans received with their solve times. Used when the
  // folder has no footsteps_planned.csv / solver_times.csv.
  std::optional<std::string> plant_touchdowns;  // <name>_touchdowns.csv
  std::optional<std::string> plant_plans;       // <name>_plans.csv
};

/// Finds the files of a run folder. The plant CSV is the one *.csv whose header starts with
/// "time,tick,base_x"; throws InputError when there is none (or more than one and no summary names
/// one). `scenario_override` (may be empty) wins over the folder's own files.
RunFiles discoverRun(const std::string& dir, const std::string& scenario_override = {});

/// Reads a JSON file; throws InputError naming the file on a parse error.
nlohmann::json readJsonFile(const std::string& path);

}  // namespace stride::viewer
