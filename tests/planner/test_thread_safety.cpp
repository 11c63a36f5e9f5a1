// OMPL runs planners in parallel (ParallelPlan, Benchmark with several threads, MoveIt's
// parallel attempts). Several DiffusionSamplers' sample() calls and two DdpPlanners on one
// loaded model must be able to run at once and give what they give alone with the same seeds.
//
// Not under ThreadSanitizer: libtorch's OpenMP runtime (libgomp) is not instrumented, and TSan
// reports its internal synchronisation as races (docs/HARDENING.md, "Thread safety").
// The shared model is read-only after loading; each call has its own random stream.
#include <gtest/gtest.h>

#include <thread>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "ompl_ddp/planner/ddp_planner.h"
#include "planner_fixture.h"

using namespace ompl_ddp;

namespace {

std::vector<Eigen::Vector3d> positions(const geometry::Path& path) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : path) out.push_back(p.position);
  return out;
}

std::vector<std::vector<double>> solveOnce(const std::shared_ptr<const sampling::DiffusionSampler>& sampler,
                                           std::uint64_t seed) {
  auto ss = ompl_ddp::testing::makeSetup();
  ompl_ddp::testing::setOpenQuery(*ss);
  auto planner = std::make_shared<planner::DdpPlanner>(ss->getSpaceInformation(), sampler);
  planner->setSamplerOptions(ompl_ddp::testing::fastOptions(sampling::Strategy::CfgDense));
  planner->params().setParam("seed", std::to_string(seed));
  planner->params().setParam("max_batches", "2");
  ss->setPlanner(planner);
  const auto status = ss->solve(30.0);
  std::vector<std::vector<double>> out;
  if (!status) return out;
  for (const auto* s : ss->getSolutionPath().getStates()) {
    const auto* se3 = s->template as<ompl::base::SE3StateSpace::StateType>();
    out.push_back({se3->getX(), se3->getY(), se3->getZ()});
  }
  return out;
}

}  // namespace

TEST(ThreadSafety, ConcurrentSamplesOnOneModelEqualSamplesAlone) {
  const auto& f = ompl_ddp::testing::plannerFixture();
  const geometry::Pose start(ompl_ddp::testing::kOpenStart, Eigen::Quaterniond::Identity());
  const geometry::Pose goal(ompl_ddp::testing::kOpenGoal, Eigen::Quaterniond::Identity());
  constexpr int kThreads = 4;
  std::vector<std::vector<Eigen::Vector3d>> alone(kThreads), together(kThreads);
  for (int i = 0; i < kThreads; ++i) {
    auto o = ompl_ddp::testing::fastOptions(i % 2 == 0 ? sampling::Strategy::CfgDenseCg : sampling::Strategy::CfgSparse);
    o.seed = 100 + static_cast<std::uint64_t>(i);
    alone[static_cast<std::size_t>(i)] = positions(f.sampler->sample(start, goal, o).paths[0]);
  }
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      auto o = ompl_ddp::testing::fastOptions(i % 2 == 0 ? sampling::Strategy::CfgDenseCg : sampling::Strategy::CfgSparse);
      o.seed = 100 + static_cast<std::uint64_t>(i);
      for (int repeat = 0; repeat < 3; ++repeat) {
        together[static_cast<std::size_t>(i)] = positions(f.sampler->sample(start, goal, o).paths[0]);
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < kThreads; ++i) EXPECT_EQ(alone[static_cast<std::size_t>(i)], together[static_cast<std::size_t>(i)]) << i;
}

TEST(ThreadSafety, TwoDdpPlannersInParallelSolveAsTheyDoAlone) {
  const auto& f = ompl_ddp::testing::plannerFixture();
  const auto a_alone = solveOnce(f.sampler, 7);
  const auto b_alone = solveOnce(f.sampler, 8);
  ASSERT_FALSE(a_alone.empty());
  ASSERT_FALSE(b_alone.empty());
  std::vector<std::vector<double>> a, b;
  std::thread ta([&] { a = solveOnce(f.sampler, 7); });
  std::thread tb([&] { b = solveOnce(f.sampler, 8); });
  ta.join();
  tb.join();
  EXPECT_EQ(a, a_alone);
  EXPECT_EQ(b, b_alone);
  EXPECT_NE(a_alone, b_alone);
}
