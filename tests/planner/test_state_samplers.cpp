// DiffusionBatchCache and the diffusion state samplers: one batch per problem, valid states within
// bounds, the configured mix, one sampler per thread.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>

#include "ompl_ddp/planner/diffusion_batch_cache.h"
#include "ompl_ddp/planner/state_samplers.h"
#include "ompl_ddp/planner/state_space.h"
#include "planner_fixture.h"

using namespace ompl_ddp;
namespace tp = ompl_ddp::testing;
namespace ob = ompl::base;
namespace og = ompl::geometric;
using tp::fastOptions;
using tp::makeSetup;
using tp::plannerFixture;

namespace {

struct Problem {
  og::SimpleSetupPtr ss = makeSetup();
  std::shared_ptr<planner::DiffusionBatchCache> paths;

  explicit Problem(bool across = true) {
    across ? tp::setAcross(*ss) : tp::setOpenQuery(*ss);
    ss->setup();
    paths = std::make_shared<planner::DiffusionBatchCache>(ss->getSpaceInformation(), plannerFixture().sampler, fastOptions());
    paths->setProblemDefinition(ss->getProblemDefinition());
  }
};

// Distance from a position to the nearest state of the batch.
double distanceToBatch(const planner::DiffusionBatch& batch, const ob::StateSpace& space, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const ob::State* s : batch.free_states) best = std::min(best, (planner::statePosition(space, s) - p).norm());
  return best;
}

}  // namespace

TEST(DiffusionBatchCache, SamplesOneBatchPerProblemAndChecksItsPaths) {
  Problem p;
  EXPECT_EQ(p.paths->batch(), nullptr);
  ASSERT_EQ(p.paths->prepare(), planner::BatchStatus::Ready);
  ASSERT_EQ(p.paths->prepare(), planner::BatchStatus::Ready);
  EXPECT_EQ(p.paths->batchesSampled(), 1u) << "a held batch is reused";
  const auto batch = p.paths->batch();
  ASSERT_EQ(batch->paths.size(), 4u);
  const auto& si = *p.ss->getSpaceInformation();
  for (std::size_t i = 0; i < batch->paths.size(); ++i) {
    const og::PathGeometric& path = *batch->paths[i];
    EXPECT_TRUE(si.equalStates(path.getState(0), p.ss->getProblemDefinition()->getStartState(0)));
    EXPECT_EQ(batch->valid_prefix[i], planner::validPrefixLength(si, path));
    EXPECT_EQ(batch->solves[i], batch->valid_prefix[i] == path.getStateCount());
  }
  for (const ob::State* s : batch->free_states) {
    EXPECT_TRUE(si.isValid(s));
    EXPECT_TRUE(si.satisfiesBounds(s));
  }
  const ob::State* first = batch->paths[0]->getState(3);
  p.paths->reset();
  ASSERT_EQ(p.paths->prepare(), planner::BatchStatus::Ready);
  EXPECT_EQ(p.paths->batchesSampled(), 2u);
  EXPECT_FALSE(si.equalStates(first, p.paths->batch()->paths[0]->getState(3))) << "the next batch uses the next seed";
  // A new problem drops the batch.
  auto other = std::make_shared<ob::ProblemDefinition>(p.ss->getSpaceInformation());
  other->setStartAndGoalStates(p.ss->getProblemDefinition()->getStartState(0),
                               p.ss->getProblemDefinition()->getGoal()->as<ob::GoalState>()->getState());
  p.paths->setProblemDefinition(other);
  EXPECT_EQ(p.paths->batch(), nullptr);
}

TEST(DiffusionBatchCache, ReportsAnInvalidStartInsteadOfSampling) {
  Problem p;
  tp::setQuery(*p.ss, {0.4, 0.0, 0.4}, {0.4, 0.2, 0.35});
  p.paths->setProblemDefinition(p.ss->getProblemDefinition());
  EXPECT_EQ(p.paths->prepare(), planner::BatchStatus::InvalidStart);
  EXPECT_EQ(p.paths->batchesSampled(), 0u);
  ob::ScopedState<> s(p.ss->getSpaceInformation());
  ompl::RNG rng(1);
  EXPECT_FALSE(p.paths->drawState(s.get(), rng, 0.0)) << "no batch: the caller samples uniformly";
}

TEST(DiffusionStateSampler, MixesDiffusionAndUniformSamplesWithinBounds) {
  Problem p;
  const auto& si = p.ss->getSpaceInformation();
  const ob::StateSpace& space = *si->getStateSpace();
  planner::DiffusionSamplingMix mix;
  mix.ratio = 0.4;
  mix.spread = 0.005;
  planner::useDiffusionSamplers(si, p.paths, mix);
  const ob::StateSamplerPtr sampler = si->allocStateSampler();
  auto* diffusion = dynamic_cast<planner::DiffusionStateSampler*>(sampler.get());
  ASSERT_NE(diffusion, nullptr) << "allocStateSampler() must go through the installed allocator";
  ob::ScopedState<> s(si);
  const int n = 4000;
  int near_paths = 0;
  ASSERT_EQ(p.paths->prepare(), planner::BatchStatus::Ready);
  const auto batch = p.paths->batch();
  ASSERT_NE(batch, nullptr);
  for (int i = 0; i < n; ++i) {
    sampler->sampleUniform(s.get());
    ASSERT_TRUE(si->satisfiesBounds(s.get()));
    if (distanceToBatch(*batch, space, planner::statePosition(space, s.get())) < 0.03) ++near_paths;
  }
  const double fraction = static_cast<double>(diffusion->diffusionSamples()) / n;
  EXPECT_NEAR(fraction, 0.4, 0.04);
  // Diffusion samples lie within a few spreads of the paths; uniform ones mostly do not.
  EXPECT_GE(near_paths, static_cast<int>(diffusion->diffusionSamples()) - 2);
  EXPECT_LT(near_paths, static_cast<int>(0.8 * n));
  planner::useDefaultSamplers(si);
  EXPECT_EQ(dynamic_cast<planner::DiffusionStateSampler*>(si->allocStateSampler().get()), nullptr);
}

TEST(DiffusionValidStateSampler, GivesValidStatesWithinBounds) {
  Problem p;
  const auto& si = p.ss->getSpaceInformation();
  for (double ratio : {1.0, 0.5}) {
    planner::DiffusionSamplingMix mix;
    mix.ratio = ratio;
    mix.spread = 0.02;
    si->setValidStateSamplerAllocator(planner::diffusionValidStateSamplerAllocator(p.paths, mix));
    const ob::ValidStateSamplerPtr sampler = si->allocValidStateSampler();
    auto* diffusion = dynamic_cast<planner::DiffusionValidStateSampler*>(sampler.get());
    ASSERT_NE(diffusion, nullptr);
    ob::ScopedState<> s(si);
    for (int i = 0; i < 1000; ++i) {
      ASSERT_TRUE(sampler->sample(s.get()));
      ASSERT_TRUE(si->isValid(s.get()));
      ASSERT_TRUE(si->satisfiesBounds(s.get()));
    }
    if (ratio == 1.0) {
      EXPECT_EQ(diffusion->diffusionSamples(), 1000u);
    } else {
      EXPECT_NEAR(diffusion->diffusionSamples() / 1000.0, 0.5, 0.07);
    }
  }
  si->clearValidStateSamplerAllocator();
}

TEST(DiffusionStateSampler, AllocatorsHandOutOneSamplerPerThreadSharingOneBatch) {
  Problem p;
  const auto& si = p.ss->getSpaceInformation();
  const auto allocate = planner::diffusionStateSamplerAllocator(p.paths, {0.7, 0.01});
  const auto allocate_valid = planner::diffusionValidStateSamplerAllocator(p.paths, {0.7, 0.01});
  std::vector<ob::StateSamplerPtr> samplers;
  std::vector<ob::ValidStateSamplerPtr> valid_samplers;
  for (int t = 0; t < 4; ++t) {
    samplers.push_back(allocate(si->getStateSpace().get()));
    valid_samplers.push_back(allocate_valid(si.get()));
  }
  EXPECT_NE(samplers[0], samplers[1]);
  std::vector<int> bad(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      ob::State* s = si->allocState();
      for (int i = 0; i < 2000; ++i) {
        samplers[static_cast<std::size_t>(t)]->sampleUniform(s);
        if (!si->satisfiesBounds(s)) ++bad[static_cast<std::size_t>(t)];
        if (!valid_samplers[static_cast<std::size_t>(t)]->sample(s) || !si->isValid(s)) ++bad[static_cast<std::size_t>(t)];
      }
      si->freeState(s);
    });
  }
  for (auto& th : threads) th.join();
  for (int b : bad) EXPECT_EQ(b, 0);
  EXPECT_EQ(p.paths->batchesSampled(), 1u) << "the threads waited for one batch instead of sampling four";
}

// Informed RRT*'s mix: every sample inside the informed set (heuristic solution cost within the
// bounds), diffusion states at the ratio while they are inside, the objective's sampler otherwise.
TEST(DiffusionInformedSampler, MixesDiffusionStatesInsideTheInformedSetWithInformedSamples) {
  Problem p;
  const auto& si = p.ss->getSpaceInformation();
  const ob::ProblemDefinitionPtr& pdef = p.ss->getProblemDefinition();
  const auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  pdef->setOptimizationObjective(objective);
  ASSERT_EQ(p.paths->prepare(), planner::BatchStatus::Ready);
  const ob::InformedSamplerPtr informed = objective->allocInformedStateSampler(pdef, 100);
  planner::DiffusionInformedSampler sampler(pdef, 100, informed, p.paths, {0.5, 0.005});
  ob::ScopedState<> s(si);
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(sampler.sampleUniform(s.get(), objective->infiniteCost()));
    ASSERT_TRUE(si->satisfiesBounds(s.get()));
  }
  EXPECT_NEAR(sampler.diffusionSamples() / static_cast<double>(n), 0.5, 0.05) << "without a bound every diffusion state is inside";

  // A bound that half the batch's states meet: a diffusion sample meets it by the full heuristic
  // (start to state to goal in SE(3)), every other sample by the objective's sampler's own.
  std::vector<double> costs;
  for (const ob::State* st : p.paths->batch()->free_states) costs.push_back(sampler.heuristicSolnCost(st).value());
  std::nth_element(costs.begin(), costs.begin() + static_cast<long>(costs.size() / 2), costs.end());
  const ob::Cost bound(costs[costs.size() / 2]);
  const auto check = [&](const ob::Cost& lower, const ob::Cost& upper, int calls) {
    unsigned long inside = 0;
    for (int i = 0; i < calls; ++i) {
      const unsigned long before = sampler.diffusionSamples();
      const bool got = lower.value() > 0 ? sampler.sampleUniform(s.get(), lower, upper) : sampler.sampleUniform(s.get(), upper);
      const bool diffusion = sampler.diffusionSamples() > before;
      if (!got) continue;  // the objective's sampler may give up
      const double c = (diffusion ? sampler.heuristicSolnCost(s.get()) : informed->heuristicSolnCost(s.get())).value();
      EXPECT_LT(c, upper.value()) << (diffusion ? "diffusion" : "informed");
      EXPECT_GE(c, lower.value()) << (diffusion ? "diffusion" : "informed");
      inside += diffusion ? 1 : 0;
    }
    return inside;
  };
  const unsigned long inside = check(ob::Cost(0.0), bound, n);
  EXPECT_GT(inside, static_cast<unsigned long>(n / 10));
  EXPECT_LE(inside, static_cast<unsigned long>(0.56 * n));
  check(ob::Cost(bound.value() * 0.98), bound, 200);  // between two bounds: nothing below the lower one
  EXPECT_TRUE(sampler.hasInformedMeasure());
  EXPECT_THROW(planner::DiffusionInformedSampler(pdef, 100, nullptr, p.paths, {}), std::invalid_argument);
}

TEST(DiffusionSamplingMix, RatioAndSpreadAreChecked) {
  EXPECT_THROW(planner::validate(planner::DiffusionSamplingMix{1.5, 0.0}), std::invalid_argument);
  EXPECT_THROW(planner::validate(planner::DiffusionSamplingMix{0.5, -0.1}), std::invalid_argument);
  EXPECT_NO_THROW(planner::validate(planner::DiffusionSamplingMix{0.0, 0.0}));
}
