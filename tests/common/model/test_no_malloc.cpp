// Once RobotData is built, the algorithms do not allocate. Two nets catch an allocation:
// - Eigen's own: this binary compiles the model library's sources with EIGEN_RUNTIME_NO_MALLOC, and
//   Eigen::internal::set_is_malloc_allowed(false) makes any Eigen heap allocation assert;
// - the C++ heap: operator new is replaced here and counts calls while the guard is up.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include "model_test_util.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* countedAlloc(std::size_t size, std::size_t alignment) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (size == 0) size = 1;
  void* p = alignment > alignof(std::max_align_t)
                ? std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment)
                : std::malloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return countedAlloc(size, 0); }
void* operator new[](std::size_t size) { return countedAlloc(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) {
  return countedAlloc(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return countedAlloc(size, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace stride::model {
namespace {

class NoAllocationGuard {
 public:
  NoAllocationGuard() {
    g_allocations = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAllocationGuard() {
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
  }
  long allocations() const { return g_allocations.load(); }
};

TEST(NoMalloc, TheGuardCatchesAnAllocation) {
  // the net works: a std::vector growing under the guard is counted
  long counted = 0;
  {
    NoAllocationGuard guard;
    std::vector<int> grows;
    grows.push_back(1);
    counted = guard.allocations();
  }
  EXPECT_GE(counted, 1);
}

TEST(NoMalloc, AlgorithmsDoNotAllocateAfterDataIsBuilt) {
  const RobotModel& model = test::humanoid();
  RobotData data(model);
  test::RandomStates rs(31);
  const Eigen::VectorXd q = rs.configuration(model);
  const Eigen::VectorXd v = rs.vector(model.nv(), 1.0);
  const Eigen::VectorXd a = rs.vector(model.nv(), 1.0);
  Matrix6Xd J(6, model.nv());
  Eigen::VectorXd q_out(model.nq()), v_out(model.nv());
  std::array<FrameWrench, 2> wrenches{};
  wrenches[0].frame = model.footFrame(Foot::kRight);
  wrenches[0].wrench << 0, 0, 120, 1, 2, 3;
  wrenches[1].frame = model.toeFrame(Foot::kLeft);
  wrenches[1].reference = ReferenceFrame::kLocal;
  wrenches[1].wrench << 1, 0, 100, 0, 0, 0;
  double sink = 0.0;  // keeps the results alive
  long allocations = -1;
  {
    NoAllocationGuard guard;
    forwardKinematics(model, data, q);
    forwardKinematics(model, data, q, v);
    sink += updateFramePlacements(model, data)[0].translation.x();
    for (Foot f : {Foot::kRight, Foot::kLeft}) {
      for (int frame : {model.footFrame(f), model.toeFrame(f), model.heelFrame(f)}) {
        sink += framePlacement(model, data, frame).translation.z();
        sink += frameVelocity(model, data, frame, ReferenceFrame::kWorldAligned).sum();
        sink += frameJdotQdot(model, data, frame, ReferenceFrame::kWorldAligned).sum();
        sink += frameJdotQdot(model, data, frame, ReferenceFrame::kLocal).sum();
      }
    }
    computeJointJacobians(model, data, q);
    computeJointJacobians(model, data);
    getFrameJacobian(model, data, model.toeFrame(Foot::kRight), ReferenceFrame::kWorldAligned, J);
    getFrameJacobian(model, data, model.heelFrame(Foot::kLeft), ReferenceFrame::kLocal, J);
    frameJacobian(model, data, q, model.baseFrame(), ReferenceFrame::kLocal, J);
    sink += J.sum();
    sink += crba(model, data, q)(0, 0);
    sink += nonlinearEffects(model, data, q, v)[0];
    sink += computeGeneralizedGravity(model, data, q)[0];
    sink += rnea(model, data, q, v, a)[0];
    sink += rnea(model, data, q, v, a, wrenches)[0];
    sink += centerOfMass(model, data, q).z();
    sink += comJacobian(model, data, q)(0, 0);
    sink += centroidalMomentumMatrix(model, data, q)(0, 0);
    sink += centroidalMomentumBias(model, data, q, v)[0];
    sink += compositeInertiaAboutCom(model, data, q)(0, 0);
    computeAllTerms(model, data, q, v);
    integrate(model, q, v, q_out);
    difference(model, q, q_out, v_out);
    sink += basePlacement(q).translation.x();
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace stride::model
