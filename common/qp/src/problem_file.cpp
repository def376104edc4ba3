// JSON problem files (format in docs/qp.md): sparse triplets for P, A, G; ±inf and NaN as strings.
#include "stride/qp/problem_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace stride::qp {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "stride-qp-problem";
constexpr int kVersion = 1;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw ProblemFileError(file_ + ": field '" + field + "': " + what);
  }

  const json& member(const json& obj, const std::string& key, const std::string& path) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(path + key, "missing");
    return *it;
  }

  double number(const json& v, const std::string& field) const {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s == "inf" || s == "+inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
      fail(field,
           "string \"" + s + "\" is not a number (use a number, \"inf\", \"-inf\" or \"nan\")");
    }
    fail(field, "expected a number, got " + v.dump());
  }

  int integer(const json& v, const std::string& field) const {
    if (!v.is_number_integer()) fail(field, "expected an integer, got " + v.dump());
    const auto i = v.get<long long>();
    if (i < 0 || i > std::numeric_limits<int>::max())
      fail(field, "value " + v.dump() + " out of range");
    return static_cast<int>(i);
  }

  Eigen::VectorXd vector(const json& v, const std::string& field, int expected) const {
    if (!v.is_array()) fail(field, "expected an array");
    if (static_cast<int>(v.size()) != expected) {
      fail(field,
           "has " + std::to_string(v.size()) + " entries, expected " + std::to_string(expected));
    }
    Eigen::VectorXd out(expected);
    for (int i = 0; i < expected; ++i) out[i] = number(v[i], field + "[" + std::to_string(i) + "]");
    return out;
  }

  Eigen::SparseMatrix<double> matrix(const json& obj, const std::string& key, int rows,
                                     int cols) const {
    const json& m = member(obj, key, "");
    if (!m.is_object()) fail(key, "expected an object with rows, cols, row, col, value");
    const int r = integer(member(m, "rows", key + "."), key + ".rows");
    const int c = integer(member(m, "cols", key + "."), key + ".cols");
    if (r != rows)
      fail(key + ".rows", "is " + std::to_string(r) + ", expected " + std::to_string(rows));
    if (c != cols)
      fail(key + ".cols", "is " + std::to_string(c) + ", expected " + std::to_string(cols));
    const json& ri = member(m, "row", key + ".");
    const json& ci = member(m, "col", key + ".");
    const json& vi = member(m, "value", key + ".");
    if (!ri.is_array() || !ci.is_array() || !vi.is_array())
      fail(key, "row, col and value must be arrays");
    if (ri.size() != ci.size() || ri.size() != vi.size()) {
      fail(key, "row, col and value have different lengths (" + std::to_string(ri.size()) + ", " +
                    std::to_string(ci.size()) + ", " + std::to_string(vi.size()) + ")");
    }
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(ri.size());
    for (std::size_t k = 0; k < ri.size(); ++k) {
      // (appending instead of "[" + … + "]" avoids GCC 12's false -Wrestrict, PR 105329)
      std::string at(1, '[');
      at += std::to_string(k);
      at += ']';
      const int i = integer(ri[k], key + ".row" + at);
      const int j = integer(ci[k], key + ".col" + at);
      if (i >= rows)
        fail(key + ".row" + at, "index " + std::to_string(i) + " >= rows " + std::to_string(rows));
      if (j >= cols)
        fail(key + ".col" + at, "index " + std::to_string(j) + " >= cols " + std::to_string(cols));
      t.emplace_back(i, j, number(vi[k], key + ".value" + at));
    }
    Eigen::SparseMatrix<double> out(rows, cols);
    out.setFromTriplets(t.begin(), t.end());  // duplicates are summed
    out.makeCompressed();
    return out;
  }

 private:
  std::string file_;
};

json encode(double v) {
  if (std::isnan(v)) return "nan";
  if (v == std::numeric_limits<double>::infinity()) return "inf";
  if (v == -std::numeric_limits<double>::infinity()) return "-inf";
  return v;
}

json encode(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(encode(v[i]));
  return a;
}

json encode(const Eigen::SparseMatrix<double>& m) {
  json row = json::array(), col = json::array(), value = json::array();
  for (int c = 0; c < m.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it) {
      row.push_back(it.row());
      col.push_back(it.col());
      value.push_back(encode(it.value()));
    }
  }
  return {{"rows", m.rows()}, {"cols", m.cols()}, {"row", row}, {"col", col}, {"value", value}};
}

QpStatus statusFromString(const Reader& reader, const std::string& s) {
  for (QpStatus st :
       {QpStatus::kSolved, QpStatus::kMaxIterations, QpStatus::kPrimalInfeasible,
        QpStatus::kDualInfeasible, QpStatus::kNumericalError, QpStatus::kInvalidInput}) {
    if (toString(st) == s) return st;
  }
  reader.fail("answer.status", "unknown status \"" + s + "\"");
}

}  // namespace

ProblemFile readProblemFile(const std::filesystem::path& path) {
  const Reader reader(path.string());
  std::ifstream in(path);
  if (!in) throw ProblemFileError(path.string() + ": cannot open file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number that overflows a double (found by tests/fuzz)
    throw ProblemFileError(path.string() + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) reader.fail("(top level)", "expected a JSON object");
  const json& format = reader.member(j, "format", "");
  if (!format.is_string() || format.get<std::string>() != kFormat) {
    reader.fail("format", "expected \"" + std::string(kFormat) + "\", got " + format.dump());
  }
  const int version = reader.integer(reader.member(j, "version", ""), "version");
  if (version != kVersion) reader.fail("version", "unsupported version " + std::to_string(version));

  ProblemFile file;
  if (j.contains("name") && j["name"].is_string()) file.name = j["name"].get<std::string>();
  if (j.contains("description") && j["description"].is_string()) {
    file.description = j["description"].get<std::string>();
  }
  const int n = reader.integer(reader.member(j, "n", ""), "n");
  const int n_eq = reader.integer(reader.member(j, "n_eq", ""), "n_eq");
  const int n_ineq = reader.integer(reader.member(j, "n_ineq", ""), "n_ineq");
  SparseQpProblem& p = file.problem;
  p.P = reader.matrix(j, "P", n, n);
  p.q = reader.vector(reader.member(j, "q", ""), "q", n);
  p.A = reader.matrix(j, "A", n_eq, n);
  p.b = reader.vector(reader.member(j, "b", ""), "b", n_eq);
  p.G = reader.matrix(j, "G", n_ineq, n);
  p.l = reader.vector(reader.member(j, "l", ""), "l", n_ineq);
  p.u = reader.vector(reader.member(j, "u", ""), "u", n_ineq);
  p.x_lower = j.contains("x_lower") ? reader.vector(j["x_lower"], "x_lower", n) : Eigen::VectorXd();
  p.x_upper = j.contains("x_upper") ? reader.vector(j["x_upper"], "x_upper", n) : Eigen::VectorXd();

  if (j.contains("answer") && !j["answer"].is_null()) {
    const json& a = j["answer"];
    if (!a.is_object()) reader.fail("answer", "expected an object");
    QpResult r;
    const json& status = reader.member(a, "status", "answer.");
    if (!status.is_string()) reader.fail("answer.status", "expected a string");
    r.status = statusFromString(reader, status.get<std::string>());
    r.x = reader.vector(reader.member(a, "x", "answer."), "answer.x", n);
    r.y_eq = a.contains("y_eq") ? reader.vector(a["y_eq"], "answer.y_eq", n_eq)
                                : Eigen::VectorXd::Zero(n_eq).eval();
    r.z_ineq = a.contains("z_ineq") ? reader.vector(a["z_ineq"], "answer.z_ineq", n_ineq)
                                    : Eigen::VectorXd::Zero(n_ineq).eval();
    r.z_bound = a.contains("z_bound") ? reader.vector(a["z_bound"], "answer.z_bound", n)
                                      : Eigen::VectorXd::Zero(n).eval();
    const auto optional_number = [&](const char* key, double& out) {
      if (a.contains(key)) out = reader.number(a[key], std::string("answer.") + key);
    };
    optional_number("objective", r.objective);
    optional_number("primal_residual", r.primal_residual);
    optional_number("dual_residual", r.dual_residual);
    optional_number("complementarity_gap", r.complementarity_gap);
    optional_number("relative_primal_residual", r.relative_primal_residual);
    optional_number("relative_dual_residual", r.relative_dual_residual);
    optional_number("relative_gap", r.relative_gap);
    optional_number("relative_row_complementarity", r.relative_row_complementarity);
    optional_number("solve_time_s", r.solve_time_s);
    if (a.contains("iterations"))
      r.iterations = reader.integer(a["iterations"], "answer.iterations");
    if (a.contains("message") && a["message"].is_string())
      r.message = a["message"].get<std::string>();
    file.answer = std::move(r);
  }
  return file;
}

void writeProblemFile(const std::filesystem::path& path, const ProblemFile& file) {
  const SparseQpProblem& p = file.problem;
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["name"] = file.name;
  j["description"] = file.description;
  j["n"] = p.q.size();
  j["n_eq"] = p.b.size();
  j["n_ineq"] = p.l.size();
  j["P"] = encode(p.P);
  j["q"] = encode(p.q);
  j["A"] = encode(p.A);
  j["b"] = encode(p.b);
  j["G"] = encode(p.G);
  j["l"] = encode(p.l);
  j["u"] = encode(p.u);
  if (p.x_lower.size()) j["x_lower"] = encode(p.x_lower);
  if (p.x_upper.size()) j["x_upper"] = encode(p.x_upper);
  if (file.answer) {
    const QpResult& r = *file.answer;
    j["answer"] = {{"status", std::string(toString(r.status))},
                   {"x", encode(r.x)},
                   {"y_eq", encode(r.y_eq)},
                   {"z_ineq", encode(r.z_ineq)},
                   {"z_bound", encode(r.z_bound)},
                   {"objective", encode(r.objective)},
                   {"primal_residual", encode(r.primal_residual)},
                   {"dual_residual", encode(r.dual_residual)},
                   {"complementarity_gap", encode(r.complementarity_gap)},
                   {"relative_primal_residual", encode(r.relative_primal_residual)},
                   {"relative_dual_residual", encode(r.relative_dual_residual)},
                   {"relative_gap", encode(r.relative_gap)},
                   {"relative_row_complementarity", encode(r.relative_row_complementarity)},
                   {"iterations", r.iterations},
                   {"solve_time_s", encode(r.solve_time_s)},
                   {"message", r.message}};
  }
  std::ofstream out(path);
  if (!out) throw ProblemFileError(path.string() + ": cannot open file for writing");
  out << j.dump(1) << '\n';
  if (!out) throw ProblemFileError(path.string() + ": write failed");
}

void writeProblemFile(const std::filesystem::path& path, const SparseQpProblem& problem,
                      const QpResult* answer, const std::string& name) {
  ProblemFile file;
  file.name = name;
  file.problem = problem;
  if (answer != nullptr) file.answer = *answer;
  writeProblemFile(path, file);
}

void writeProblemFile(const std::filesystem::path& path, const DenseQpProblem& problem,
                      const QpResult* answer, const std::string& name) {
  writeProblemFile(path, toSparse(problem), answer, name);
}

}  // namespace stride::qp
