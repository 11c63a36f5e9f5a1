// SeededRRTstar: RRT* that starts from a diffusion path and keeps improving it.
#pragma once

#include <memory>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include "ompl_ddp/planner/diffusion_seed.h"

namespace ompl_ddp::planner {

/**
   @anchor gSeededRRTstar
   @par Short description
   RRT* (Karaman and Frazzoli) whose tree starts from a Denoising Diffusion Planner path.
   Before the first iteration for a problem, one batch of diffusion paths is sampled
   (DiffusionBatchCache, within the termination condition) and the cheapest valid path to the goal
   is inserted into the tree as a chain of motions from the start: RRT* holds it as its first
   solution (reported through the problem's intermediate-solution callback) and spends the
   rest of the time rewiring and improving it, as RRT* does with its own first solution.
   Without a valid path the longest valid prefix nearest the goal is inserted instead. The
   random samples mix diffusion states with uniform ones (DiffusionStateSampler, parameters
   diffusion_ratio and diffusion_spread); with informed sampling (Informed RRT*'s settings) the
   diffusion states inside the informed set mix with the objective's informed samples
   (DiffusionInformedSampler) at the same ratio; rejection sampling alone takes precedence.
   A path of your own can be given instead (setSeedPath()).

   @par External documentation
   S. Karaman, E. Frazzoli, Sampling-based algorithms for optimal motion planning, IJRR 30(7),
   2011. M. Nikken, N. Botteghi, W. Roozing, F. Califano, Denoising Diffusion Planner:
   Learning Complex Paths from Low-Quality Demonstrations, arXiv:2410.21497, 2024.
*/
class SeededRRTstar : public ompl::geometric::RRTstar {
public:
  /// `cache` may be null: then only a path given with setSeedPath() seeds the tree and the
  /// samples are uniform. Throws std::invalid_argument for a bad mix, ompl::Exception for a
  /// cache of another SpaceInformation.
  SeededRRTstar(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<DiffusionBatchCache> cache,
                const DiffusionSamplingMix& mix = {});
  ~SeededRRTstar() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Also drops the diffusion batch: the next solve() samples a new one.
  void clear() override;
  void setProblemDefinition(const ompl::base::ProblemDefinitionPtr& pdef) override;
  /// RRTstar's data and the properties "seed states INTEGER", "diffusion samples INTEGER" (drawn
  /// by its sampler), "denoise time REAL", "samples INTEGER" and "valid samples INTEGER" (of the batch).
  void getPlannerData(ompl::base::PlannerData& data) const override;

  /// Seed the tree with this path (its first state must be the start) instead of a diffusion path.
  void setSeedPath(const ompl::geometric::PathGeometric& path) { seed_.setSeedPath(path); }
  void clearSeedPath() { seed_.clearSeedPath(); }

  /// Parameters diffusion_ratio and diffusion_spread (DiffusionSamplingMix); throw
  /// std::invalid_argument out of range.
  void setDiffusionRatio(double ratio) { seed_.setRatio(ratio); }
  double getDiffusionRatio() const { return seed_.mix().ratio; }
  void setDiffusionSpread(double metres) { seed_.setSpread(metres); }
  double getDiffusionSpread() const { return seed_.mix().spread; }

  /// Cost of the inserted seed when it reached the goal (NaN otherwise), and its state count.
  double getSeedCost() const { return seed_cost_; }
  unsigned int getSeedStateCount() const { return seed_states_; }
  const std::shared_ptr<DiffusionBatchCache>& getDiffusionBatchCache() const { return seed_.paths(); }

private:
  void insertSeed(const ompl::geometric::PathGeometric& path, std::size_t valid_states);

  DiffusionSeed seed_;
  double seed_cost_;
  unsigned int seed_states_{0};
};

}  // namespace ompl_ddp::planner
