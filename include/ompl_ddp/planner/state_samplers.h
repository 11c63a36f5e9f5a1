// Diffusion samplers that seed OMPL's classic planners: states drawn from diffusion paths
// for the current start and goal, mixed with the space's uniform samples. Planners that call
// allocStateSampler() (RRT, RRT*, RRTConnect, LazyPRM, FMT) get a DiffusionStateSampler
// through the state space's allocator; PRM, SPARS and SPARStwo call allocValidStateSampler()
// and get a DiffusionValidStateSampler through the SpaceInformation's allocator.
#pragma once

#include <memory>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/samplers/InformedStateSampler.h>

#include "ompl_ddp/planner/diffusion_batch_cache.h"

namespace ompl_ddp::planner {

/// How diffusion and uniform samples are mixed.
struct DiffusionSamplingMix {
  /// Probability that a sample comes from the diffusion paths; the rest are uniform, so the
  /// planners keep their probabilistic completeness (ratio < 1).
  double ratio{0.5};
  /// Standard deviation (metres) of the Gaussian that moves a drawn state's position, so that
  /// the samples cover a tube around the paths instead of repeating their states.
  double spread{0.01};
};
/// Throws std::invalid_argument naming the field when ratio is not in [0, 1] or spread < 0.
void validate(const DiffusionSamplingMix& mix);

/// The diffusion side of both samplers: whether a sample comes from the diffusion paths, and
/// the draw of one of their states with its spread.
class DiffusionDraws {
public:
  /// Throws std::invalid_argument for a bad mix.
  DiffusionDraws(std::shared_ptr<DiffusionBatchCache> paths, const DiffusionSamplingMix& mix);
  /// True with probability `ratio`: this sample should come from the diffusion paths.
  bool chosen(ompl::RNG& rng) const { return mix_.ratio > 0.0 && rng.uniform01() < mix_.ratio; }
  /// DiffusionBatchCache::drawState with the spread; false when there is nothing to draw.
  bool draw(ompl::base::State* state, ompl::RNG& rng) const { return paths_->drawState(state, rng, mix_.spread); }
  /// Counts a diffusion sample handed out.
  void handedOut() { ++count_; }
  unsigned long count() const { return count_; }

private:
  std::shared_ptr<DiffusionBatchCache> paths_;
  DiffusionSamplingMix mix_;
  unsigned long count_{0};
};

/// sampleUniform() returns a diffusion state with probability `ratio`, else the space's own
/// uniform sample; sampleUniformNear() and sampleGaussian() are the space's own. The first
/// diffusion draw samples a batch if none is held (DiffusionBatchCache::drawState).
class DiffusionStateSampler : public ompl::base::StateSampler {
public:
  DiffusionStateSampler(const ompl::base::StateSpace* space, std::shared_ptr<DiffusionBatchCache> paths, const DiffusionSamplingMix& mix);

  void sampleUniform(ompl::base::State* state) override;
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean, double stdDev) override;

  /// Diffusion samples handed out so far.
  unsigned long diffusionSamples() const { return draws_.count(); }

private:
  DiffusionDraws draws_;
  ompl::base::StateSamplerPtr uniform_;
};

/// sample() returns, with probability `ratio`, a diffusion state that the validity checker
/// accepts (after the spread), else a uniform valid sample; sampleNear() is uniform.
class DiffusionValidStateSampler : public ompl::base::ValidStateSampler {
public:
  DiffusionValidStateSampler(const ompl::base::SpaceInformation* si, std::shared_ptr<DiffusionBatchCache> paths,
                             const DiffusionSamplingMix& mix);

  bool sample(ompl::base::State* state) override;
  bool sampleNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;

  unsigned long diffusionSamples() const { return draws_.count(); }

private:
  DiffusionDraws draws_;
  ompl::base::ValidStateSamplerPtr uniform_;
  ompl::RNG rng_;
};

/// The informed planners' (Informed RRT*) mix: with probability `ratio` a diffusion state inside
/// the informed set (its heuristic solution cost within the bounds; a few draws are tried), else
/// the objective's own informed sample (`informed`, e.g. OMPL's PathLengthDirectInfSampler).
/// Every sample lies in the informed set as the objective's sampler's do, and 1 − ratio of
/// them are that sampler's, so informed sampling keeps its guarantees; the measure is
/// `informed`'s.
class DiffusionInformedSampler : public ompl::base::InformedSampler {
public:
  /// Throws std::invalid_argument for a bad mix or a null `informed`.
  DiffusionInformedSampler(const ompl::base::ProblemDefinitionPtr& pdef, unsigned int max_calls, ompl::base::InformedSamplerPtr informed,
                           std::shared_ptr<DiffusionBatchCache> paths, const DiffusionSamplingMix& mix);

  bool sampleUniform(ompl::base::State* state, const ompl::base::Cost& max_cost) override;
  bool sampleUniform(ompl::base::State* state, const ompl::base::Cost& min_cost, const ompl::base::Cost& max_cost) override;
  bool hasInformedMeasure() const override { return informed_->hasInformedMeasure(); }
  double getInformedMeasure(const ompl::base::Cost& current_cost) const override {
    return informed_->getInformedMeasure(current_cost);
  }

  unsigned long diffusionSamples() const { return draws_.count(); }

private:
  /// A diffusion state whose heuristic cost is within [min_cost, max_cost), in a few draws.
  bool drawInside(ompl::base::State* state, const ompl::base::Cost& min_cost, const ompl::base::Cost& max_cost);

  ompl::base::InformedSamplerPtr informed_;
  DiffusionDraws draws_;
  ompl::RNG rng_;
};

/// For StateSpace::setStateSamplerAllocator(): a new DiffusionStateSampler per call (OMPL
/// allocates one per planner and thread); they share `paths`, which is thread-safe.
ompl::base::StateSamplerAllocator diffusionStateSamplerAllocator(std::shared_ptr<DiffusionBatchCache> paths,
                                                                 const DiffusionSamplingMix& mix = {});
/// For SpaceInformation::setValidStateSamplerAllocator(), the same way.
ompl::base::ValidStateSamplerAllocator diffusionValidStateSamplerAllocator(std::shared_ptr<DiffusionBatchCache> paths,
                                                                           const DiffusionSamplingMix& mix = {});

/// Installs both allocators: si's valid-state sampler and its state space's state sampler.
void useDiffusionSamplers(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<DiffusionBatchCache> paths,
                          const DiffusionSamplingMix& mix = {});
/// Restores OMPL's default samplers on si and its state space.
void useDefaultSamplers(const ompl::base::SpaceInformationPtr& si);

}  // namespace ompl_ddp::planner
