// DdpPlanner: the Denoising Diffusion Planner as an OMPL planner. Select it like RRTConnect,
// configure it by parameter name (ompl_planning.yaml, Benchmark), read its figures in
// benchmark logs.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include "ompl_ddp/planner/diffusion_batch_cache.h"
#include "ompl_ddp/planner/sampler_parameters.h"
#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::planner {

/**
   @anchor gDDP
   @par Short description
   DDP samples whole paths from a denoising diffusion model trained only on straight,
   low-quality end-effector paths labelled with obstacle returns. The start and goal are
   inpainted into the path, classifier-free guidance on a high return steers it away from
   obstacles and cost guidance (end-effector distance to the goal, FCL collision cost) refines
   it; the strategy parameter selects one of the paper's five combinations. Each solve() draws
   batches of `samples` paths of `horizon` + 1 states (best-of-n), checks every path with the
   SpaceInformation's state validity checker and motion validator, and stops at the first
   batch that holds a valid path to the goal; the cheapest such path (by the problem's
   optimization objective, path length without one) is the exact solution. When the time runs
   out first, the valid prefix that ends nearest the goal is reported as an approximate
   solution with its distance to the goal. The termination condition is polled between
   denoising steps. Repeated solve() calls draw new batches (the seed advances) and keep the
   best path found so far.

   Works in an SE3StateSpace (the model's space) or, for position-only problems, a
   RealVectorStateSpace(3), whose states take the scene's default orientation. Goals: a
   GoalState, or any GoalSampleableRegion (a goal state is sampled for each batch).

   @par External documentation
   M. Nikken, N. Botteghi, W. Roozing, F. Califano, Denoising Diffusion Planner: Learning
   Complex Paths from Low-Quality Demonstrations, arXiv:2410.21497, 2024.
   <a href="https://arxiv.org/abs/2410.21497">[arXiv]</a>
*/
class DdpPlanner : public ompl::base::Planner {
public:
  /// Without a model: set the parameters model_dir and scene_file (as a configuration file
  /// does) before solving.
  explicit DdpPlanner(const ompl::base::SpaceInformationPtr& si);
  /// With a loaded sampler (models and scene); several planners may share one.
  DdpPlanner(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const sampling::DiffusionSampler> sampler);
  /// Loads DIR/dense.ckpt and DIR/sparse.ckpt for `scene` (std::invalid_argument on failure).
  DdpPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& model_dir, const scene::Scene& scene);
  /// Loads the models of DIR that plan in any scene of their workspace (the general model, or a
  /// prior trained on an empty scene): the scene is read from the SpaceInformation's own
  /// StateValidityChecker when solving (planner/validity_scene.h), once per checker and again
  /// after clear(). Unless a collision cost weight was set, it plans with the preset general's
  /// collision cost (sampling/option_table.h). std::invalid_argument when a model plans only in
  /// its own scene (give it one), or when the space's bounds leave the workspace the models were
  /// trained on.
  DdpPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& model_dir);
  ~DdpPlanner() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void clearQuery() override;
  void setup() override;
  void setProblemDefinition(const ompl::base::ProblemDefinitionPtr& pdef) override;
  /// The valid prefixes of every sampled path (one chain per path from the start vertex; the
  /// goal vertex where a path solved), and the properties "batches INTEGER",
  /// "samples INTEGER", "valid samples INTEGER", "denoising steps INTEGER" and
  /// "denoise time REAL" (seconds) since clear().
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setSampler(std::shared_ptr<const sampling::DiffusionSampler> sampler);
  std::shared_ptr<const sampling::DiffusionSampler> getSampler() const { return sampler_; }

  /// All sampler options at once; throws std::invalid_argument (sampling::validate).
  void setSamplerOptions(const sampling::SamplerOptions& options);
  const sampling::SamplerOptions& getSamplerOptions() const { return options_; }

  // The parameters, one typed setter each. Each is also declared by name for
  // params().setParams(), with its range; the sampler's options are described, with their
  // ranges, in their table (sampling/option_table.h), DdpPlanner's own in plannerParameters()
  // (planner/sampler_parameters.h). The setters throw std::invalid_argument naming the
  // parameter and the value, which setParams() reports and turns into `false`. Constraints
  // between parameters (repeats against the horizon, samples x horizon) are checked when solving.

  void setStrategy(const std::string& name);  ///< cfg-dense, cfg-sparse, cg, cfg-dense+cg or cfg-sparse+cg
  std::string getStrategy() const;
  void setHorizon(int horizon);
  int getHorizon() const { return options_.horizon; }
  void setSamples(int samples);
  int getSamples() const { return options_.samples; }
  void setSteps(int steps);
  int getSteps() const { return options_.steps; }
  void setEta(double eta);
  double getEta() const { return options_.eta; }
  void setGuidanceScale(double w);
  double getGuidanceScale() const { return options_.guidance_scale; }
  void setLateGuidanceScale(double w);
  double getLateGuidanceScale() const { return options_.late_guidance_scale; }
  void setGuidanceSwitch(double fraction);
  double getGuidanceSwitch() const { return options_.guidance_switch; }
  /// NaN = the model's default (sampling::defaultReturnCondition).
  void setReturnCondition(double c);
  double getReturnCondition() const;
  /// The declared parameter: a number, or "default" (also "" and "nan") for the model's default.
  void setReturnConditionText(const std::string& text);
  std::string getReturnConditionText() const;
  void setStartRepeats(int repeats);
  int getStartRepeats() const { return options_.start_repeats; }
  void setGoalRepeats(int repeats);
  int getGoalRepeats() const { return options_.goal_repeats; }
  void setCostWeightEndEffector(double w);
  /// The weight in use: the strategy's default while none was set (sampling::endEffectorWeight).
  double getCostWeightEndEffector() const { return sampling::endEffectorWeight(options_); }
  void setCostWeightCollision(double w);
  /// The weight in use: the strategy's default while none was set (sampling::collisionWeight).
  double getCostWeightCollision() const { return sampling::collisionWeight(options_); }
  void setCollisionMargin(double metres);
  double getCollisionMargin() const { return options_.collision_margin; }
  void setRetime(bool retime);
  bool getRetime() const { return options_.retime; }
  void setPreferShort(bool prefer_short);
  bool getPreferShort() const { return options_.prefer_short; }
  void setStartNoise(double fraction);
  double getStartNoise() const { return options_.start_noise; }
  void setHarmonize(int passes);
  int getHarmonize() const { return options_.harmonize; }
  void setSteer(double steer);
  double getSteer() const { return options_.steer; }
  /// Seed of the first batch; batch b after it uses seed + b. Setting it restarts the sequence.
  void setSeed(std::uint64_t seed);
  std::uint64_t getSeed() const { return options_.seed; }
  /// Batches one solve() may draw; 0 = until a solution is found or the time is up.
  void setMaxBatches(unsigned int batches);
  unsigned int getMaxBatches() const { return max_batches_; }
  /// Loads the models of a directory for the scene (from scene_file or the constructor); with
  /// no scene yet, models that plan in any scene read it from the validity checker when
  /// solving, and others are loaded when scene_file is set.
  void setModelDirectory(const std::string& dir);
  const std::string& getModelDirectory() const { return model_dir_; }
  /// Reads a scene file: the world the sampler's cost guidance and checks use.
  void setSceneFile(const std::string& path);
  const std::string& getSceneFile() const { return scene_file_; }

  // Figures since clear().
  unsigned int getBatchCount() const { return batches_; }
  unsigned int getSampleCount() const { return samples_; }
  unsigned int getValidSampleCount() const { return valid_samples_; }
  unsigned int getDenoisingStepCount() const { return steps_; }
  double getDenoiseSeconds() const { return denoise_seconds_; }
  /// Cost of the best exact solution so far, +infinity without one.
  double getBestCost() const { return best_cost_; }

private:
  void declareParameters();
  /// A model, valid options and the batch cache for the problem; logs why not.
  bool readyToSolve();
  /// Takes in one batch's paths; true when it holds an exact solution.
  bool takeBatch(const DiffusionBatch& batch, const ompl::base::OptimizationObjective& objective);
  void setOption(const char* name, double value);
  void setOptionText(const SamplerParameter& parameter, const std::string& text);
  void loadModels();
  /// The sampler of any-scene models for the scene of the SpaceInformation's validity checker.
  void readSceneFromValidityChecker();
  void resetSearch();
  void rebuildPaths();

  std::shared_ptr<const sampling::DiffusionSampler> sampler_;
  std::shared_ptr<DiffusionBatchCache> paths_;
  sampling::SamplerOptions options_;
  unsigned int max_batches_{0};
  std::string model_dir_;
  std::string scene_file_;
  std::optional<scene::Scene> scene_;
  /// Models that plan in any scene, waiting for the scene of the validity checker.
  std::optional<sampling::ModelSet> any_scene_models_;
  /// The validity checker the sampler's scene was read from (none: a scene file or a sampler).
  const ompl::base::StateValidityChecker* scene_checker_{nullptr};

  // Search state, reset by clear() and by a new problem.
  std::vector<std::shared_ptr<ompl::geometric::PathGeometric>> explored_;  // valid prefixes
  std::vector<bool> explored_solves_;
  std::shared_ptr<ompl::geometric::PathGeometric> best_solution_;
  std::shared_ptr<ompl::geometric::PathGeometric> best_approximate_;
  double best_approximate_distance_;
  std::atomic<double> best_cost_;
  std::atomic<unsigned int> batches_{0}, samples_{0}, valid_samples_{0}, steps_{0};
  std::atomic<double> denoise_seconds_{0.0};
};

}  // namespace ompl_ddp::planner
