// stride-qp: replay QP problem files.
//
//   stride-qp solve FILE [--dense | --active-set] [--max-iter N] [--tol T] [--repeat R]
//                        [--no-equilibration] [--ruiz PASSES] [--write-answer]
//
// --write-answer replaces the answer stored in FILE by this solve's (only when it is solved), e.g.
// to re-solve the committed problems after a solver change:
//   stride-qp solve tests/data/qp_mpc_turn_tick50.json --tol 1e-9 --write-answer
//
// Prints status, objective, residuals, iterations and solve time, and compares with the answer
// stored in the file if there is one. Exit code: 0 solved, 1 not solved, 2 bad usage or file.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "stride/qp/qp.hpp"

namespace {

int usage() {
  std::fprintf(
      stderr,
      "usage: stride-qp solve FILE [--dense | --active-set] [--max-iter N] [--tol T] "
      "[--repeat R] [--no-equilibration] [--ruiz PASSES] [--write-answer]\n"
      "  --dense       use the dense interior point (default: the sparse one)\n"
      "  --active-set  use the dense active-set solver (falls back to the interior point)\n"
      "  --max-iter N  iteration limit (default 60)\n"
      "  --tol T       primal, dual and gap tolerance (default 1e-6)\n"
      "  --repeat R    solve R times and report the median time\n"
      "  --no-equilibration  solve the problem as given (default: rows and cost normalized)\n"
      "  --ruiz PASSES  additional Ruiz passes of the KKT matrix (default 0)\n"
      "  --write-answer  store this solve as the file's answer (when solved)\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace stride::qp;
  if (argc < 3 || std::strcmp(argv[1], "solve") != 0) return usage();
  const std::string path = argv[2];
  QpSettings settings;
  bool dense = false;
  bool active_set = false;
  bool write_answer = false;
  int repeat = 1;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "stride-qp: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    try {
      if (arg == "--dense") {
        dense = true;
      } else if (arg == "--active-set") {
        active_set = true;
      } else if (arg == "--max-iter") {
        const char* v = value("--max-iter");
        if (v == nullptr) return 2;
        settings.max_iterations = std::stoi(v);
      } else if (arg == "--tol") {
        const char* v = value("--tol");
        if (v == nullptr) return 2;
        settings.primal_tolerance = settings.dual_tolerance = settings.gap_tolerance = std::stod(v);
      } else if (arg == "--write-answer") {
        write_answer = true;
      } else if (arg == "--no-equilibration") {
        settings.equilibrate = false;
      } else if (arg == "--ruiz") {
        const char* v = value("--ruiz");
        if (v == nullptr) return 2;
        settings.ruiz_passes = std::max(0, std::stoi(v));
      } else if (arg == "--repeat") {
        const char* v = value("--repeat");
        if (v == nullptr) return 2;
        repeat = std::max(1, std::stoi(v));
      } else {
        std::fprintf(stderr, "stride-qp: unknown option '%s'\n", arg.c_str());
        return usage();
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "stride-qp: bad value for %s\n", arg.c_str());
      return 2;
    }
  }

  ProblemFile file;
  try {
    file = readProblemFile(path);
  } catch (const ProblemFileError& e) {
    std::fprintf(stderr, "stride-qp: %s\n", e.what());
    return 2;
  }
  const QpDimensions dims = file.problem.dimensions();
  std::printf("problem      %s (%s)\n", path.c_str(),
              file.name.empty() ? "unnamed" : file.name.c_str());
  std::printf("size         n = %d, n_eq = %d, n_ineq = %d, nnz(P, A, G) = (%ld, %ld, %ld)\n",
              dims.n, dims.n_eq, dims.n_ineq, static_cast<long>(file.problem.P.nonZeros()),
              static_cast<long>(file.problem.A.nonZeros()),
              static_cast<long>(file.problem.G.nonZeros()));

  QpResult result;
  std::vector<double> times;
  std::string solver_name = "sparse interior point";
  if (active_set) {
    const DenseQpProblem problem = toDense(file.problem);
    ActiveSetQpSolver solver(dims, settings);
    for (int k = 0; k < repeat; ++k) {
      (void)solver.solve(problem);
      times.push_back(solver.result().solve_time_s);
    }
    result = solver.result();
    solver_name =
        result.algorithm == QpAlgorithm::kActiveSet
            ? "dense active set (" + std::to_string(result.active_constraints) +
                  " active constraints)"
            : "dense interior point, after the active set gave up: " + solver.lastFallbackReason();
  } else if (dense) {
    solver_name = "dense interior point";
    const DenseQpProblem problem = toDense(file.problem);
    DenseQpSolver solver(dims, settings);
    for (int k = 0; k < repeat; ++k) {
      (void)solver.solve(problem);
      times.push_back(solver.result().solve_time_s);
    }
    result = solver.result();
  } else {
    SparseQpSolver solver;
    solver.settings() = settings;
    for (int k = 0; k < repeat; ++k) {
      (void)solver.solve(file.problem);
      times.push_back(solver.result().solve_time_s);
    }
    result = solver.result();
  }
  std::sort(times.begin(), times.end());
  const double median = times[times.size() / 2];

  std::printf("solver       %s\n", solver_name.c_str());
  std::printf("status       %s\n", std::string(toString(result.status)).c_str());
  if (!result.message.empty()) std::printf("message      %s\n", result.message.c_str());
  std::printf("objective    %.12g\n", result.objective);
  std::printf("primal res.  %.3e (relative %.3e)\n", result.primal_residual,
              result.relative_primal_residual);
  std::printf("dual res.    %.3e (relative %.3e)\n", result.dual_residual,
              result.relative_dual_residual);
  std::printf("gap          %.3e (relative %.3e)\n", result.complementarity_gap,
              result.relative_gap);
  std::printf("rows compl.  %.3e (relative, worst row)\n", result.relative_row_complementarity);
  std::printf("iterations   %d\n", result.iterations);
  if (repeat > 1) {
    std::printf("time         %.1f us median of %d (min %.1f, max %.1f)\n", 1e6 * median, repeat,
                1e6 * times.front(), 1e6 * times.back());
  } else {
    std::printf("time         %.1f us\n", 1e6 * median);
  }
  if (file.answer && result.x.size() == file.answer->x.size()) {
    const double dx = (result.x - file.answer->x).lpNorm<Eigen::Infinity>();
    std::printf("stored       %s, objective %.12g, |x - x_stored|_inf = %.3e\n",
                std::string(toString(file.answer->status)).c_str(), file.answer->objective, dx);
  }
  if (write_answer && result.status == QpStatus::kSolved) {
    file.answer = result;
    try {
      writeProblemFile(path, file);
    } catch (const ProblemFileError& e) {
      std::fprintf(stderr, "stride-qp: %s\n", e.what());
      return 2;
    }
    std::printf("written      answer stored in %s\n", path.c_str());
  }
  return result.status == QpStatus::kSolved ? 0 : 1;
}
