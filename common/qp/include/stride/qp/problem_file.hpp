// Replayable QP problem files (JSON, format in docs/qp.md).
//
// Controllers dump a problem that failed, users replay it with `stride-qp solve FILE`.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "stride/qp/types.hpp"

namespace stride::qp {

/// Thrown for an unreadable or malformed problem file; what() names the file, field and value.
class ProblemFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The contents of a problem file: the problem and, optionally, a stored answer to compare against.
struct ProblemFile {
  std::string name;         // short identifier, e.g. "mpc_midstance"
  std::string description;  // free text: where the problem came from
  SparseQpProblem problem;
  std::optional<QpResult> answer;  // status, x, multipliers, objective, residuals, iterations
};

/// Reads and validates the file format (not the problem: call validate() for that).
[[nodiscard]] ProblemFile readProblemFile(const std::filesystem::path& path);

/// Writes the file (overwrites). Throws ProblemFileError when the file cannot be written.
void writeProblemFile(const std::filesystem::path& path, const ProblemFile& file);
void writeProblemFile(const std::filesystem::path& path, const SparseQpProblem& problem,
                      const QpResult* answer = nullptr, const std::string& name = "");
void writeProblemFile(const std::filesystem::path& path, const DenseQpProblem& problem,
                      const QpResult* answer = nullptr, const std::string& name = "");

}  // namespace stride::qp
