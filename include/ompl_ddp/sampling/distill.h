// The distilled model of a scene: a dense model that learns the sampler's own output. The
// teacher (the scene's dense model with the sampler's defaults: 12 steps with 3 harmonizing
// passes, guidance in two parts, particle resampling) plans random queries; its valid paths,
// labelled by the scene, become the data of a student that starts from the teacher's weights
// and learns those paths with both ends known as the sampler pins them. Measured on scn1, the
// student was no better than its teacher at the same passes; with end input and only the
// short paths of each batch (end_input, keep_within) 4 passes of n paths without harmonizing
// match or pass the teacher's 45 of 2n except for 0.1-0.3 cm larger jumps into the pinned
// states (models/README.md, "Fast queries"), which a loss weight beside the pinned states
// (end_weight) shrinks to within 0.04 cm of the default's, and re-timing the teacher's paths
// (teacher_options.retime: the student learns evenly spaced paths) to about half the
// default's. The shipped models/SCN/fast.ckpt are such students (scripts/train_models.sh makes
// them); the preset distilled samples them. Over
// random scenes (scenes) the teacher is the general model and the student keeps its scene input
// (tried once, less valid than its teacher: models/README.md, "The general model").
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "ompl_ddp/model/trainer.h"
#include "ompl_ddp/sampling/sampler.h"

namespace ompl_ddp::sampling {

struct DistillOptions {
  std::string scene_file;
  /// Instead of scene_file, random scenes ("random:N", scene::randomScenes of scene_seed) for a
  /// teacher of any scene (models/general): the queries are split over them and the student
  /// learns each path with its scene, as the general model's training does.
  std::string scenes;
  std::uint64_t scene_seed{7};
  std::string teacher;  ///< the scene's dense model checkpoint (or the general model)
  /// The student checkpoint to write (models/SCENE/fast.ckpt); the teacher's paths are kept
  /// as out + ".paths.npz", so that a second run trains from them without sampling again.
  std::string out;
  int queries{2000};  ///< half crossing queries (crossingQueries), half any two free poses; over all scenes
  std::uint64_t query_seed{7};
  SamplerOptions teacher_options;  ///< the teacher's sampler: the defaults, strategy cfg-dense
  std::int64_t steps{10000};       ///< the student's training steps
  std::int64_t checkpoint_every{2000};
  /// The student reads both ends and its progress as input (model::NetworkConfig::end_input),
  /// its input convolution widened from the teacher's with zeros for the new channels.
  bool end_input{false};
  /// Of each teacher batch, the valid paths no longer than (1 + keep_within) times its shortest
  /// valid one: the student learns the paths the best of n would choose instead of every valid
  /// sample (infinity: every valid path).
  double keep_within{std::numeric_limits<double>::infinity()};
  /// The student's loss weight on the states beside the pinned ends (model::TrainConfig::end_weight).
  double end_weight{0.0};
  bool resume{false};
  bool progress{true};
  std::string command;  ///< recorded in the student checkpoint
};

struct DistillReport {
  int queries{0};
  int paths{0};                 ///< valid teacher paths the student learned from
  bool reused_paths{false};     ///< read from out + ".paths.npz"
  double teacher_seconds{0};
  model::TrainReport train;
};

/// Samples the teacher's paths (unless kept from an earlier run) and trains the student.
/// Throws std::invalid_argument for bad options, model::CheckpointError for a teacher that does
/// not load or was not trained for the scene.
DistillReport distill(const DistillOptions& options);

}  // namespace ompl_ddp::sampling
