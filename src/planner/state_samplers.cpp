#include "ompl_ddp/planner/state_samplers.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/samplers/UniformValidStateSampler.h>

namespace ompl_ddp::planner {

namespace ob = ompl::base;

void validate(const DiffusionSamplingMix& mix) {
  if (!(mix.ratio >= 0.0 && mix.ratio <= 1.0)) {
    throw std::invalid_argument("diffusion sample ratio must be in [0, 1], got " + std::to_string(mix.ratio));
  }
  if (!(mix.spread >= 0.0) || !std::isfinite(mix.spread)) {
    throw std::invalid_argument("diffusion sample spread must be >= 0 m, got " + std::to_string(mix.spread));
  }
}

DiffusionDraws::DiffusionDraws(std::shared_ptr<DiffusionBatchCache> paths, const DiffusionSamplingMix& mix)
    : paths_(std::move(paths)), mix_(mix) {
  validate(mix_);
}

DiffusionStateSampler::DiffusionStateSampler(const ob::StateSpace* space, std::shared_ptr<DiffusionBatchCache> paths,
                                             const DiffusionSamplingMix& mix)
    : ob::StateSampler(space), draws_(std::move(paths), mix), uniform_(space->allocDefaultStateSampler()) {}

void DiffusionStateSampler::sampleUniform(ob::State* state) {
  if (draws_.chosen(rng_) && draws_.draw(state, rng_)) {
    draws_.handedOut();
    return;
  }
  uniform_->sampleUniform(state);
}

void DiffusionStateSampler::sampleUniformNear(ob::State* state, const ob::State* near, double distance) {
  uniform_->sampleUniformNear(state, near, distance);
}

void DiffusionStateSampler::sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) {
  uniform_->sampleGaussian(state, mean, stdDev);
}

DiffusionValidStateSampler::DiffusionValidStateSampler(const ob::SpaceInformation* si, std::shared_ptr<DiffusionBatchCache> paths,
                                                       const DiffusionSamplingMix& mix)
    : ob::ValidStateSampler(si), draws_(std::move(paths), mix), uniform_(std::make_shared<ob::UniformValidStateSampler>(si)) {
  name_ = "diffusion";
}

bool DiffusionValidStateSampler::sample(ob::State* state) {
  if (draws_.chosen(rng_)) {
    // The drawn states are valid; the spread can move one into an obstacle, so try a few.
    for (unsigned int attempt = 0; attempt < attempts_; ++attempt) {
      if (!draws_.draw(state, rng_)) break;
      if (si_->isValid(state)) {
        draws_.handedOut();
        return true;
      }
    }
  }
  return uniform_->sample(state);
}

bool DiffusionValidStateSampler::sampleNear(ob::State* state, const ob::State* near, double distance) {
  return uniform_->sampleNear(state, near, distance);
}

DiffusionInformedSampler::DiffusionInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls,
                                                   ob::InformedSamplerPtr informed, std::shared_ptr<DiffusionBatchCache> paths,
                                                   const DiffusionSamplingMix& mix)
    : ob::InformedSampler(pdef, max_calls), informed_(std::move(informed)), draws_(std::move(paths), mix) {
  if (!informed_) throw std::invalid_argument("DiffusionInformedSampler needs the objective's informed sampler");
}

bool DiffusionInformedSampler::drawInside(ob::State* state, const ob::Cost& min_cost, const ob::Cost& max_cost) {
  constexpr int kDraws = 10;  // the drawn states lie near paths of about the best cost: most are inside
  for (int attempt = 0; attempt < kDraws; ++attempt) {
    if (!draws_.draw(state, rng_)) return false;
    const ob::Cost c = heuristicSolnCost(state);
    if (opt_->isCostBetterThan(c, max_cost) && !opt_->isCostBetterThan(c, min_cost)) {
      draws_.handedOut();
      return true;
    }
  }
  return false;
}

bool DiffusionInformedSampler::sampleUniform(ob::State* state, const ob::Cost& max_cost) {
  if (draws_.chosen(rng_) && drawInside(state, opt_->identityCost(), max_cost)) return true;
  return informed_->sampleUniform(state, max_cost);
}

bool DiffusionInformedSampler::sampleUniform(ob::State* state, const ob::Cost& min_cost, const ob::Cost& max_cost) {
  if (draws_.chosen(rng_) && drawInside(state, min_cost, max_cost)) return true;
  return informed_->sampleUniform(state, min_cost, max_cost);
}

ob::StateSamplerAllocator diffusionStateSamplerAllocator(std::shared_ptr<DiffusionBatchCache> paths, const DiffusionSamplingMix& mix) {
  validate(mix);
  return [paths, mix](const ob::StateSpace* space) -> ob::StateSamplerPtr {
    return std::make_shared<DiffusionStateSampler>(space, paths, mix);
  };
}

ob::ValidStateSamplerAllocator diffusionValidStateSamplerAllocator(std::shared_ptr<DiffusionBatchCache> paths,
                                                                   const DiffusionSamplingMix& mix) {
  validate(mix);
  return [paths, mix](const ob::SpaceInformation* si) -> ob::ValidStateSamplerPtr {
    return std::make_shared<DiffusionValidStateSampler>(si, paths, mix);
  };
}

void useDiffusionSamplers(const ob::SpaceInformationPtr& si, std::shared_ptr<DiffusionBatchCache> paths, const DiffusionSamplingMix& mix) {
  si->setValidStateSamplerAllocator(diffusionValidStateSamplerAllocator(paths, mix));
  si->getStateSpace()->setStateSamplerAllocator(diffusionStateSamplerAllocator(paths, mix));
}

void useDefaultSamplers(const ob::SpaceInformationPtr& si) {
  si->clearValidStateSamplerAllocator();
  si->getStateSpace()->clearStateSamplerAllocator();
}

}  // namespace ompl_ddp::planner
