// Problem files: exact round trip, the committed benchmark problems, clear errors for bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "random_qp.hpp"
#include "stride/qp/qp.hpp"

namespace stride::qp {
namespace {

namespace fs = std::filesystem;

fs::path tempPath(const std::string& name) {
  return fs::temp_directory_path() / ("stride_qp_test_" + std::to_string(::getpid()) + "_" + name);
}

void expectSameMatrix(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  EXPECT_EQ(Eigen::MatrixXd(a), Eigen::MatrixXd(b));
}

TEST(QpProblemFile, RoundTripIsExactIncludingInfinitiesAndTheAnswer) {
  DenseQpProblem dense = testing::randomQp({.n = 15, .n_eq = 4, .n_ineq = 12, .seed = 8});
  dense.x_upper[3] = kInf;  // explicit infinities on both sides
  dense.x_lower[5] = -kInf;
  const SparseQpProblem p = toSparse(dense);
  const QpResult answer = solveQp(p);
  ASSERT_EQ(answer.status, QpStatus::kSolved);
  const fs::path path = tempPath("roundtrip.json");
  writeProblemFile(path, p, &answer, "roundtrip");
  const ProblemFile back = readProblemFile(path);
  fs::remove(path);
  EXPECT_EQ(back.name, "roundtrip");
  expectSameMatrix(back.problem.P, p.P);
  expectSameMatrix(back.problem.A, p.A);
  expectSameMatrix(back.problem.G, p.G);
  EXPECT_EQ(back.problem.q, p.q);
  EXPECT_EQ(back.problem.b, p.b);
  EXPECT_EQ(back.problem.l, p.l);  // bit-exact doubles, ±inf kept
  EXPECT_EQ(back.problem.u, p.u);
  EXPECT_EQ(back.problem.x_lower, p.x_lower);
  EXPECT_EQ(back.problem.x_upper, p.x_upper);
  ASSERT_TRUE(back.answer.has_value());
  EXPECT_EQ(back.answer->status, QpStatus::kSolved);
  EXPECT_EQ(back.answer->x, answer.x);
  EXPECT_EQ(back.answer->z_ineq, answer.z_ineq);
  EXPECT_EQ(back.answer->objective, answer.objective);
  EXPECT_EQ(back.answer->iterations, answer.iterations);
}

TEST(QpProblemFile, NanSurvivesTheFileAndIsRejectedOnSolve) {
  // a controller dumps a bad problem; the replay must show the same invalid input
  DenseQpProblem dense = testing::randomQp({.n = 5, .n_eq = 1, .n_ineq = 2, .seed = 1});
  dense.q[2] = std::nan("");
  const fs::path path = tempPath("nan.json");
  writeProblemFile(path, dense);
  const ProblemFile back = readProblemFile(path);
  fs::remove(path);
  EXPECT_TRUE(std::isnan(back.problem.q[2]));
  const QpResult r = solveQp(back.problem);
  EXPECT_EQ(r.status, QpStatus::kInvalidInput);
  EXPECT_NE(r.message.find("q[2]"), std::string::npos) << r.message;
}

// Every problem committed in tests/data carries an answer (re-solve one with `stride-qp solve FILE
// --tol 1e-9 --write-answer`): the answer must be a KKT point of its problem, and today's solve
// must find it. A stale answer (tests/data/qp_mpc_turn_tick50.json kept one from before the
// row-wise complementarity test, 3.8e-3 off) fails here.
TEST(QpProblemFile, EveryStoredAnswerMatchesTodaysSolve) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(STRIDE_SOURCE_DIR) / "tests/data")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("qp_", 0) != 0 || entry.path().extension() != ".json") continue;
    SCOPED_TRACE(name);
    ++files;
    const ProblemFile file = readProblemFile(entry.path());
    ASSERT_TRUE(file.answer.has_value());
    EXPECT_EQ(file.answer->status, QpStatus::kSolved);
    ASSERT_TRUE(validate(file.problem));
    QpResult stored = *file.answer;
    evaluateKkt(file.problem, stored);
    EXPECT_LE(stored.relative_primal_residual, 1e-6);
    EXPECT_LE(stored.relative_dual_residual, 1e-6);
    EXPECT_LE(stored.relative_gap, 1e-6);
    EXPECT_LE(stored.relative_row_complementarity, 1e-6);
    const QpResult today = solveQp(file.problem);
    ASSERT_EQ(today.status, QpStatus::kSolved) << today.message;
    // measured: at most 6.0e-5 between a default solve and one at 1e-9
    EXPECT_LE((today.x - file.answer->x).lpNorm<Eigen::Infinity>(), 1.2e-4);
    EXPECT_NEAR(today.objective, file.answer->objective, 1e-6 * (1 + std::abs(today.objective)));
  }
  EXPECT_EQ(files, 5);
}

// writes `text` to a file, reads it, and expects a ProblemFileError mentioning `needle`
void expectFileError(const std::string& text, const std::string& needle) {
  const fs::path path = tempPath("bad.json");
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    (void)readProblemFile(path);
    ADD_FAILURE() << "no error for: " << text;
  } catch (const ProblemFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;  // names the file
  }
  fs::remove(path);
}

const std::string kHeader = R"("format": "stride-qp-problem", "version": 1, )";
const std::string kEmpty = R"({"rows": 0, "cols": 2, "row": [], "col": [], "value": []})";
std::string smallProblem(const std::string& p_value, const std::string& q, const std::string& l) {
  return "{" + kHeader +
         R"("n": 2, "n_eq": 0, "n_ineq": 1, "P": {"rows": 2, "cols": 2, "row": [0, 1], "col": [0, 1], "value": )" +
         p_value + R"(}, "q": )" + q + R"(, "A": )" + kEmpty +
         R"(, "b": [], "G": {"rows": 1, "cols": 2, "row": [0], "col": [1], "value": [1.0]}, "l": )" +
         l + R"(, "u": ["inf"]})";
}

TEST(QpProblemFile, BadFilesGiveErrorsNamingTheFieldAndValue) {
  // the well-formed baseline reads and solves
  {
    const fs::path path = tempPath("good.json");
    std::ofstream(path) << smallProblem("[1.0, 2.0]", "[1.0, -1.0]", "[\"-inf\"]");
    const ProblemFile f = readProblemFile(path);
    fs::remove(path);
    EXPECT_EQ(f.problem.u[0], kInf);
    EXPECT_EQ(solveQp(f.problem).status, QpStatus::kSolved);
  }
  expectFileError("{ not json", "not valid JSON");
  expectFileError("[1, 2]", "expected a JSON object");
  expectFileError(R"({"format": "other", "version": 1})", "field 'format'");
  expectFileError("{" + kHeader + R"("n": 2})", "field 'n_eq': missing");
  expectFileError(smallProblem("[1.0, 2.0]", "[1.0]", "[0.0]"),
                  "field 'q': has 1 entries, expected 2");
  expectFileError(smallProblem("[1.0, \"big\"]", "[1.0, 2.0]", "[0.0]"),
                  "field 'P.value[1]': string \"big\" is not a number");
  expectFileError(smallProblem("[1.0, 2.0, 3.0]", "[1.0, 2.0]", "[0.0]"),
                  "row, col and value have different lengths");
  expectFileError(smallProblem("[1.0, 2.0]", "[1.0, 2.0]", "[true]"),
                  "field 'l[0]': expected a number");
  std::string out_of_range = smallProblem("[1.0, 2.0]", "[1.0, 2.0]", "[0.0]");
  out_of_range.replace(out_of_range.find("\"row\": [0, 1]"), 13, "\"row\": [0, 7]");
  expectFileError(out_of_range, "field 'P.row[1]': index 7 >= rows 2");
  try {
    (void)readProblemFile("/nonexistent/stride_qp.json");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const ProblemFileError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace stride::qp
