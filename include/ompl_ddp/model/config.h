// Sizes of the denoising network and of its training, as stored in checkpoints. The defaults
// are the recipe of the shipped models (models/README.md, "The recipe"): `ddp train` with no
// flags trains what models/ holds (the dense model; the sparse one differs by its steps and
// TrainConfig::sparse_margin).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ompl_ddp::model {

/// The denoising network.
enum class Architecture {
  /// "unet": Diffuser's temporal U-Net: residual Conv1d blocks with GroupNorm over the time axis,
  /// one halving of the length per level, skip connections. Sees the whole training path.
  TemporalUnet,
  /// "eqnet": residual Conv1d blocks at one resolution (no down- or up-sampling), LayerNorm over
  /// the channels of each state, replicate padding, no positional input: shift-equivariant, and
  /// local, with a receptive field of (blocks + 1) * 2 * (kernel - 1) + 1 states (the Eq-Net of
  /// Clark & Shkurti 2025, "What do you need for compositional generalization in diffusion planning?").
  EqNet,
};

/// What the network's output stands for (Salimans & Ho 2022 for v).
enum class Prediction {
  Noise,     ///< "eps": the noise that was added
  Data,      ///< "x0": the clean path
  Velocity,  ///< "v" = sqrt(ab) eps - sqrt(1 - ab) x0
};

/// Weight of each training example's squared error by its noise level.
enum class LossWeighting {
  Uniform,  ///< the plain MSE of the prediction
  /// "min-snr": the error in x0 weighted by min(SNR, gamma), SNR = ab / (1 - ab) (Hang et al.
  /// 2023): per prediction, min(SNR, gamma) / SNR for eps, min(SNR, gamma) for x0,
  /// min(SNR, gamma) / (SNR + 1) for v.
  MinSnr,
};

/// Where the orientations along a sampled path come from.
enum class OrientationMode {
  /// "model": the network denoises all 7 coordinates x y z qx qy qz qw.
  Model,
  /// "progress": the network denoises the 3 position coordinates; the orientation of each state
  /// is slerped from the start to the goal orientation by its arc-length progress along the
  /// positions, as the training lines' orientations are slerped along their positions.
  Progress,
};

/// What of the scene the network sees besides the path.
enum class SceneInput {
  /// "none": nothing; the model knows the scene it was trained for, or none (a prior).
  None,
  /// "distance": at every state, the signed distance field of the scene read at that state's
  /// position in the model's own estimate of the clean path (self-conditioning; none at the
  /// first step): 5 channels, whether an estimate is given, tanh(d / scene_distance_scale) and
  /// the field's gradient. The general model: trained on many scenes, it plans in new ones.
  Distance,
  /// "distance-global": Distance's features at every state, and a code of the whole scene beside
  /// the step and return embeddings: tanh(d / scene_distance_scale) min-pooled to a coarse grid
  /// (kSceneCodeCells, about 4 cm cells), so that even the first step, which has no estimate to
  /// read features at, knows where the obstacles and their gaps are. Eq-Net only.
  DistanceGlobal,
};

/// The coarse grid of SceneInput::DistanceGlobal's scene code: cells along z, y, x.
constexpr int kSceneCodeCells[3] = {8, 13, 5};

const char* toString(Architecture a);
const char* toString(Prediction p);
const char* toString(LossWeighting w);
const char* toString(OrientationMode o);
const char* toString(SceneInput s);
/// Parsers of the names above; throw std::invalid_argument listing the valid names.
Architecture architectureFromString(const std::string& name);
Prediction predictionFromString(const std::string& name);
LossWeighting lossWeightingFromString(const std::string& name);
OrientationMode orientationModeFromString(const std::string& name);
SceneInput sceneInputFromString(const std::string& name);

struct NetworkConfig {
  Architecture architecture{Architecture::EqNet};
  int state_dim{3};             ///< channels: 7 (x, y, z, qx, qy, qz, qw) or 3 (x, y, z: OrientationMode::Progress)
  int base_dim{64};             ///< channels at the finest resolution (eqnet: of every block)
  std::vector<int> dim_mults{1, 2, 4};  ///< unet only: channel multipliers per level
  int blocks{4};                ///< eqnet only: residual blocks after the input block
  int kernel{5};                ///< temporal convolution width
  int groups{8};                ///< unet only: GroupNorm groups
  /// An extra input channel marking inpainted (known) states with 1. See TrainConfig::inpaint_prob.
  bool mask_channel{true};
  SceneInput scene_input{SceneInput::None};
  /// SceneInput::Distance: the spacing (m) of the distance grid the features are read from, and
  /// the distance (m) at which tanh(d / scale) has reached 0.76.
  double scene_resolution{0.01};
  double scene_distance_scale{0.03};

  /// The path's first and last states and each state's progress along the path (index / (L - 1))
  /// as 2 state_dim + 1 more input channels, the same at every state: every state sees both ends
  /// in one pass, which the local Eq-Net cannot (its receptive field is 41 of 129 states) and the
  /// sampler's harmonizing passes otherwise carry along the path. The ends must be known (clean)
  /// in every pass: the sampler pins them, the training needs TrainConfig::known_ends > 0. For the
  /// distilled model (sampling/distill.h).
  bool end_input{false};

  /// The input channels of the ends and the progress: 2 state_dim + 1 with end_input, else 0.
  int endChannels() const { return end_input ? 2 * state_dim + 1 : 0; }
  /// The input channels of the scene: 5 for SceneInput::Distance and DistanceGlobal, else 0.
  int sceneChannels() const { return scene_input == SceneInput::None ? 0 : 5; }
  /// The length of the scene code: kSceneCodeCells' product for SceneInput::DistanceGlobal, else 0.
  int sceneCodeSize() const {
    return scene_input == SceneInput::DistanceGlobal ? kSceneCodeCells[0] * kSceneCodeCells[1] * kSceneCodeCells[2] : 0;
  }

  /// Paths are padded internally to a multiple of this length (unet: one halving per level).
  int lengthMultiple() const {
    return architecture == Architecture::TemporalUnet ? 1 << (dim_mults.size() - 1) : 1;
  }
  /// States on each side of a state that its prediction depends on (eqnet; the unet sees all).
  int receptiveRadius() const { return (blocks + 1) * (kernel - 1); }
  /// Throws std::invalid_argument naming the field and its value when no network can be built
  /// with these sizes, or when it would have more than 5e7 parameters (a corrupt checkpoint
  /// header must not make the loader allocate gigabytes).
  void validate() const;
};

struct TrainConfig {
  int diffusion_steps{200};
  int batch{32};
  double learning_rate{2e-4};
  /// Learning rate decayed to 0 along a half cosine over the run's --steps (else constant).
  bool cosine_lr{false};
  double ema_decay{0.995};
  double cond_dropout{0.25};  ///< probability that the return embedding is zeroed (classifier-free guidance)
  Prediction prediction{Prediction::Data};
  LossWeighting loss_weighting{LossWeighting::MinSnr};
  double min_snr_gamma{5.0};
  /// Probability that a training path pauses at one of its ends: it stays at its start for its
  /// first s states, or at its goal for its last g states (s, g uniform in [1, max_inpaint]),
  /// with the line re-spaced over the other states and the return recomputed. The paused states
  /// are given clean, marked in the mask channel and left out of the loss, so the network learns
  /// the sampler's situation: a start or goal pinned to repeated states, left or reached without
  /// a jump. One end at a time: a training line whose both ends are known is fully determined,
  /// and a model trained that way learns to draw the straight segment between start and goal,
  /// through the obstacle. 0 trains the plain DDPM of the paper.
  double inpaint_prob{0.5};
  int max_inpaint{8};
  /// Of the paused paths, the fraction that pause at both ends (s start and g goal states, the
  /// line re-spaced over the states between). 0 keeps one end at a time, as above; a fraction
  /// shows the network the sampler's situation of two pinned ends.
  double pause_both{0.5};
  /// A goal pause is preceded by p more states at the goal (p uniform in [0, max_free_pause])
  /// that are not marked known and count in the loss: the network learns to reach the goal
  /// early and stay, so that a horizon longer than the path needs is filled by waiting at the
  /// goal instead of by a detour or a jump into the pinned states. 0 = none.
  int max_free_pause{24};
  /// The same at the start: a start pause is followed by q more unmarked states at the start
  /// (q uniform in [0, max_free_pause_start]): the network learns to leave late rather than jump.
  int max_free_pause_start{8};
  /// Probability that a training path is a random part of its stored line (a fraction uniform
  /// in [min_part, 1] of it, at a random place) spread over all its states: a shorter straight
  /// line at a slower pace, with its return recomputed (the data's lines are rarely short).
  /// Tried against the detours of a long horizon over a short distance; it did not remove them
  /// (models/README.md, "Parts of lines"). 0 = none.
  double part_prob{0.0};
  double min_part{0.2};
  /// Sparse reward only: a state closer than this (m) to an obstacle is labelled as a collision
  /// (reward -1) in training, so that the return the sampler asks for (0) means a clearance of
  /// at least the margin rather than of a hair. Validity and selection still use the true
  /// clearance. 0 = the paper's sparse reward.
  double sparse_margin{0.0};
  /// 0: the pauses above. N > 0: each data path is taken as it is, its first and last N states
  /// known: data of sampled paths that already rest N states at each end, as the paths of a
  /// teacher's sampler do (the distilled model, sampling/distill.h).
  int known_ends{0};
  /// Extra loss weight on the free states beside known ones: a free state d states from the
  /// nearest known state counts 1 + end_weight * exp(-(d - 1) / 4) in the loss (the loss stays
  /// a weighted mean), so that the states next to a pinned start or goal, whose error is the
  /// jump into it, are learned more closely. 0 = every free state alike.
  double end_weight{0.0};
  std::uint64_t seed{0};
};

}  // namespace ompl_ddp::model
