#include "stride/viewer/run_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace stride::viewer {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell.push_back(c);
    }
  }
  out.push_back(cell);
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::string firstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

CsvTable CsvTable::read(const std::string& path, const std::vector<std::string>& text_columns) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file");
  CsvTable t;
  t.path_ = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty file (expected a header row)");
  for (const std::string& name : splitLine(line)) t.names_.push_back(trim(name));
  for (std::size_t i = 0; i < t.names_.size(); ++i) {
    if (t.names_[i].empty())
      throw InputError(path + ":1: column " + std::to_string(i + 1) + " has an empty name");
    if (t.data_.count(t.names_[i]) || t.text_.count(t.names_[i]))
      throw InputError(path + ":1: column '" + t.names_[i] + "' appears twice");
    if (std::find(text_columns.begin(), text_columns.end(), t.names_[i]) != text_columns.end())
      t.text_[t.names_[i]];
    else
      t.data_[t.names_[i]];
  }
  std::vector<std::vector<double>*> cols;
  std::vector<std::vector<std::string>*> texts;
  for (const std::string& name : t.names_) {
    const auto d = t.data_.find(name);
    cols.push_back(d == t.data_.end() ? nullptr : &d->second);
    const auto x = t.text_.find(name);
    texts.push_back(x == t.text_.end() ? nullptr : &x->second);
  }
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = splitLine(line);
    if (cells.size() != t.names_.size())
      throw InputError(path + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                       " fields, the header has " + std::to_string(t.names_.size()));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string cell = trim(cells[i]);
      if (texts[i]) {
        texts[i]->push_back(cell);
        continue;
      }
      double value = std::nan("");
      if (!cell.empty() && cell != "nan" && cell != "NaN") {
        char* end = nullptr;
        errno = 0;
        value = std::strtod(cell.c_str(), &end);
        if (end == cell.c_str() || *end != '\0')
          throw InputError(path + ":" + std::to_string(line_no) + ": column '" + t.names_[i] +
                           "' = '" + cell + "': not a number");
      }
      cols[i]->push_back(value);
    }
    ++t.rows_;
  }
  return t;
}

bool CsvTable::has(std::string_view column) const { return data_.find(column) != data_.end(); }

const std::vector<double>& CsvTable::col(std::string_view column) const {
  const auto it = data_.find(column);
  if (it == data_.end())
    throw InputError(path_ + ": no column '" + std::string(column) + "' in the header");
  return it->second;
}

const std::vector<double>* CsvTable::find(std::string_view column) const {
  const auto it = data_.find(column);
  return it == data_.end() ? nullptr : &it->second;
}

const std::vector<std::string>& CsvTable::text(std::string_view column) const {
  const auto it = text_.find(column);
  if (it == text_.end())
    throw InputError(path_ + ": no column '" + std::string(column) + "' in the header");
  return it->second;
}

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
}

RunFiles discoverRun(const std::string& dir, const std::string& scenario_override) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a folder (expected a run folder)");
  RunFiles run;
  run.dir = dir;
  std::vector<std::string> plant_csvs, yamls, summaries;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string p = entry.path().string();
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    if (ext == ".csv" && firstLine(p).rfind("time,tick,base_x", 0) == 0) plant_csvs.push_back(p);
    if (ext == ".yaml" || ext == ".yml") yamls.push_back(p);
    if (name.size() > 13 && name.substr(name.size() - 13) == "_summary.json")
      summaries.push_back(p);
    if (name == "footsteps_planned.csv") run.footsteps_planned = p;
    if (name == "solver_times.csv") run.solver_times = p;
    if (name == "deadline_misses.csv") run.deadline_misses = p;
  }
  std::sort(plant_csvs.begin(), plant_csvs.end());
  std::sort(yamls.begin(), yamls.end());
  std::sort(summaries.begin(), summaries.end());
  if (plant_csvs.empty())
    throw InputError(dir + ": no plant log (a *.csv whose header starts with 'time,tick,base_x')");
  // the summary names its CSV; otherwise the log <name>.csv pairs with <name>_summary.json
  for (const std::string& s : summaries) {
    const fs::path stem =
        fs::path(s).filename().string().substr(0, fs::path(s).filename().string().size() - 13);
    for (const std::string& c : plant_csvs)
      if (fs::path(c).stem() == stem) {
        run.plant_csv = c;
        run.summary = s;
      }
  }
  if (run.plant_csv.empty()) {
    if (plant_csvs.size() > 1)
      throw InputError(dir + ": " + std::to_string(plant_csvs.size()) +
                       " plant logs and no <name>_summary.json to choose one");
    run.plant_csv = plant_csvs.front();
  }
  {
    const std::string stem =
        (fs::path(run.plant_csv).parent_path() / fs::path(run.plant_csv).stem()).string();
    if (fs::is_regular_file(stem + "_touchdowns.csv", ec))
      run.plant_touchdowns = stem + "_touchdowns.csv";
    if (fs::is_regular_file(stem + "_plans.csv", ec)) run.plant_plans = stem + "_plans.csv";
  }
  if (!scenario_override.empty()) {
    if (!fs::is_regular_file(scenario_override, ec))
      throw InputError(scenario_override + ": --scenario: no such file");
    run.scenario = scenario_override;
  } else if (!yamls.empty()) {
    run.scenario = yamls.front();
  } else if (run.summary) {
    const nlohmann::json j = readJsonFile(*run.summary);
    if (j.contains("source") && j["source"].is_string()) {
      const std::string src = j["source"].get<std::string>();
      if (fs::is_regular_file(src, ec)) run.scenario = src;
    }
  }
  return run;
}

}  // namespace stride::viewer
