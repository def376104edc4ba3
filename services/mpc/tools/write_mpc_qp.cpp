// stride-mpc-write-qp PATH: writes the MPC's QP for the mid-stance walking input (one touchdown in
// the horizon) as a stride::qp problem file, with the solver's answer, for the QP benchmarks.
#include <cstdio>
#include <exception>

#include "stride/model/model.hpp"
#include "stride/mpc/examples.hpp"
#include "stride/mpc/mpc.hpp"
#include "stride/qp/problem_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.json\n", argv[0]);
    return 2;
  }
  try {
    using namespace stride::mpc;
    const auto robot = stride::model::loadRobotModel(stride::model::defaultModelPath());
    const MpcModel model = makeMpcModel(robot);
    const MpcSettings settings;
    MpcWorkspace ws(settings, model);
    MpcPlan plan;
    const MpcInput in = midStanceInput(model);
    const MpcStatus status = runMpc(settings, model, in, ws, plan);
    stride::qp::ProblemFile file;
    file.name = "mpc_from_planner";
    file.description =
        "stride-mpc QP (the paper's eq. convex_MPC, N = 14, T_s = 0.04 s): mid-stance on the right "
        "foot walking forward at 0.4 m/s, one touchdown in the horizon; variables [u_0, x_1, ..., "
        "u_13, x_14, dc_1, dc_2]; written by stride-mpc-write-qp";
    file.problem = ws.qp;
    file.answer = ws.solver.result();
    stride::qp::writeProblemFile(argv[1], file);
    std::printf("%s: n = %d, n_eq = %d, n_ineq = %d, mpc status %s, qp %d iterations\n", argv[1],
                ws.layout.numVariables(), ws.layout.numEqualities(), ws.layout.numInequalities(),
                std::string(toString(status)).c_str(), plan.iterations);
    return status == MpcStatus::kSolved ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride-mpc-write-qp: %s\n", e.what());
    return 1;
  }
}
