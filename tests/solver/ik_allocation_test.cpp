// Checks that a key-pose solve with a reused workspace allocates nothing on the heap.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "solver/ik.h"

namespace {

std::atomic<long> allocations{0};

}  // namespace

// Every heap allocation of this test program goes through here and is counted.
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace ph::solver {
namespace {

TEST(IkAllocation, SolveAllocatesNothing) {
  for (Side side : {Side::kRight, Side::kLeft}) {
    const ArmModel model(ArmModelOptions{}, side);
    IkWorkspace ws;  // allocated once, outside the counted region
    std::mt19937 rng(29);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (IkMethod method :
         {IkMethod::kSimple, IkMethod::kWeighted, IkMethod::kPrior, IkMethod::kWeightedPrior}) {
      IkOptions options;
      options.method = method;
      JointVector truth = model.q_b();
      for (int j = 0; j < kNumJoints; ++j) {
        truth[j] = std::clamp(truth[j] + std::sqrt(model.sigma_squared()[j]) * normal(rng),
                              model.lower()[j], model.upper()[j]);
      }
      ForwardKinematics(model, truth, &ws.data);
      KeyPoseTargets targets;
      for (int f = 0; f < kNumFingers; ++f)
        targets.p_KF[f] = ws.data.p_KP[f];
      targets.p_KW = ws.data.p_KP[kWristPoint];

      const long before = allocations.load();
      const IkResult result = SolveKeyPose(model, targets, model.q_b(), options, &ws);
      const long after = allocations.load();
      EXPECT_EQ(after - before, 0) << ToString(method);
      EXPECT_EQ(result.status, IkStatus::kConverged);
      EXPECT_GT(result.iterations, 0);
    }
  }
}

TEST(IkAllocation, SolveWithHeightBoundsAllocatesNothing) {
  const ArmModel model(ArmModelOptions{}, Side::kRight);
  IkWorkspace ws;
  ForwardKinematics(model, model.q_b(), &ws.data);
  // Fingers 2 and 3 keep their rest positions; 4 and 5 must rise 5 mm: active height rows.
  KeyPoseTargets targets;
  for (int f : {1, 2})
    targets.p_KF[f] = ws.data.p_KP[f];
  for (int f : {3, 4})
    targets.y_KF_min[f] = ws.data.p_KP[f].y() + 0.005;
  for (IkMethod method :
       {IkMethod::kSimple, IkMethod::kWeighted, IkMethod::kPrior, IkMethod::kWeightedPrior}) {
    IkOptions options;
    options.method = method;
    const long before = allocations.load();
    const IkResult result = SolveKeyPose(model, targets, model.q_b(), options, &ws);
    const long after = allocations.load();
    EXPECT_EQ(after - before, 0) << ToString(method);
    EXPECT_EQ(result.status, IkStatus::kConverged) << ToString(method);
    ForwardKinematics(model, result.q, &ws.data);
    for (int f : {3, 4})
      EXPECT_GE(ws.data.p_KP[f].y(), *targets.y_KF_min[f] - options.tolerance_m)
          << ToString(method);
  }
}

TEST(IkAllocation, CounterSeesHeapAllocations) {
  // The counter itself works: a vector that must grow is seen.
  const long before = allocations.load();
  std::vector<double> grown(1000);
  EXPECT_GT(allocations.load() - before, 0);
  EXPECT_EQ(grown.size(), 1000u);
}

}  // namespace
}  // namespace ph::solver
