// Timings of the model algorithms on stride's 24-DoF MIT Humanoid, as a whole-body controller calls
// them each tick. Target on the 2-core CI machine: each <= 5 us median.
//   build-<you>/bin/bench_model --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "stride/model/model.hpp"

namespace {

using namespace stride::model;

// Loads the real robot once and cycles through seeded random states.
class ModelFixture : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State&) override {
    if (!model_) {
      model_ = std::make_unique<RobotModel>(loadRobotModel(
          std::string(STRIDE_SOURCE_DIR) + "/common/model/robots/mit_humanoid.urdf"));
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (int k = 0; k < kStates; ++k) {
        Eigen::VectorXd q = model_->nominalConfiguration();
        Eigen::Vector4d quat(1.0 + 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
        q.segment<4>(3) = quat.normalized();
        for (int j = 0; j < model_->numJoints(); ++j) q[7 + j] += 0.3 * u(rng);
        Eigen::VectorXd v(model_->nv()), a(model_->nv());
        for (int i = 0; i < model_->nv(); ++i) {
          v[i] = u(rng);
          a[i] = u(rng);
        }
        qs_.push_back(q);
        vs_.push_back(v);
        as_.push_back(a);
      }
    }
    data_ = std::make_unique<RobotData>(*model_);
  }
  void TearDown(const benchmark::State&) override { data_.reset(); }

 protected:
  static constexpr int kStates = 32;
  static std::unique_ptr<RobotModel> model_;
  static std::vector<Eigen::VectorXd> qs_, vs_, as_;
  std::unique_ptr<RobotData> data_;
};
std::unique_ptr<RobotModel> ModelFixture::model_;
std::vector<Eigen::VectorXd> ModelFixture::qs_, ModelFixture::vs_, ModelFixture::as_;

BENCHMARK_F(ModelFixture, ForwardKinematics)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    forwardKinematics(*model_, *data_, qs_[k], vs_[k]);
    benchmark::DoNotOptimize(data_->body_placements.back());
    k = (k + 1) % kStates;
  }
}

BENCHMARK_F(ModelFixture, Crba)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(crba(*model_, *data_, qs_[k]).data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

BENCHMARK_F(ModelFixture, Rnea)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rnea(*model_, *data_, qs_[k], vs_[k], as_[k]).data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

BENCHMARK_F(ModelFixture, NonlinearEffects)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(nonlinearEffects(*model_, *data_, qs_[k], vs_[k]).data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

// the six contact frames (sole, toe, heel of each foot): world-aligned Jacobians and J̇v
BENCHMARK_F(ModelFixture, ContactJacobiansAndJdotV)(benchmark::State& state) {
  std::vector<int> frames;
  for (Foot f : {Foot::kRight, Foot::kLeft}) {
    frames.push_back(model_->footFrame(f));
    frames.push_back(model_->toeFrame(f));
    frames.push_back(model_->heelFrame(f));
  }
  std::vector<Matrix6Xd> J(frames.size(), Matrix6Xd(6, model_->nv()));
  std::vector<Vector6d> jdot_v(frames.size());
  int k = 0;
  for (auto _ : state) {
    forwardKinematics(*model_, *data_, qs_[k], vs_[k]);
    computeJointJacobians(*model_, *data_);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      getFrameJacobian(*model_, *data_, frames[i], ReferenceFrame::kWorldAligned, J[i]);
      jdot_v[i] = frameJdotQdot(*model_, *data_, frames[i], ReferenceFrame::kWorldAligned);
    }
    benchmark::DoNotOptimize(J.back().data());
    benchmark::DoNotOptimize(jdot_v.back().data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

BENCHMARK_F(ModelFixture, CentroidalMomentumMatrix)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(centroidalMomentumMatrix(*model_, *data_, qs_[k]).data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

BENCHMARK_F(ModelFixture, CentroidalMomentumMatrixAndBias)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(centroidalMomentumBias(*model_, *data_, qs_[k], vs_[k]).data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

BENCHMARK_F(ModelFixture, CompositeInertiaAboutCom)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(compositeInertiaAboutCom(*model_, *data_, qs_[k]).data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

// everything a whole-body controller tick needs (FK, frames, J, H, C, CoM, A_G, Ȧ_G v)
BENCHMARK_F(ModelFixture, ComputeAllTerms)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    computeAllTerms(*model_, *data_, qs_[k], vs_[k]);
    benchmark::DoNotOptimize(data_->H.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kStates;
  }
}

}  // namespace
