#include "ompl_ddp/model/config.h"
#include "ompl_ddp/model/model.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ompl_ddp::model {

namespace {

template <typename E>
struct Named {
  E value;
  const char* name;
};

constexpr Named<Architecture> kArchitectures[] = {{Architecture::TemporalUnet, "unet"}, {Architecture::EqNet, "eqnet"}};
constexpr Named<Prediction> kPredictions[] = {{Prediction::Noise, "eps"}, {Prediction::Data, "x0"}, {Prediction::Velocity, "v"}};
constexpr Named<LossWeighting> kWeightings[] = {{LossWeighting::Uniform, "uniform"}, {LossWeighting::MinSnr, "min-snr"}};
constexpr Named<OrientationMode> kOrientations[] = {{OrientationMode::Model, "model"}, {OrientationMode::Progress, "progress"}};
constexpr Named<SceneInput> kSceneInputs[] = {{SceneInput::None, "none"}, {SceneInput::Distance, "distance"},
                                               {SceneInput::DistanceGlobal, "distance-global"}};
constexpr Named<ModelScope> kScopes[] = {{ModelScope::Scene, "scene"}, {ModelScope::Workspace, "workspace"}};

template <typename E, std::size_t N>
const char* nameOf(const Named<E> (&table)[N], E value) {
  for (const auto& e : table) {
    if (e.value == value) return e.name;
  }
  return "?";
}

template <typename E, std::size_t N>
E valueOf(const Named<E> (&table)[N], const std::string& name, const char* what) {
  std::string known;
  for (const auto& e : table) {
    if (name == e.name) return e.value;
    known += (known.empty() ? "" : ", ") + std::string(e.name);
  }
  throw std::invalid_argument(std::string("unknown ") + what + " \"" + name + "\" (known: " + known + ")");
}

}  // namespace

const char* toString(Architecture a) { return nameOf(kArchitectures, a); }
const char* toString(Prediction p) { return nameOf(kPredictions, p); }
const char* toString(LossWeighting w) { return nameOf(kWeightings, w); }
const char* toString(OrientationMode o) { return nameOf(kOrientations, o); }
Architecture architectureFromString(const std::string& n) { return valueOf(kArchitectures, n, "architecture"); }
Prediction predictionFromString(const std::string& n) { return valueOf(kPredictions, n, "prediction"); }
LossWeighting lossWeightingFromString(const std::string& n) { return valueOf(kWeightings, n, "loss weighting"); }
OrientationMode orientationModeFromString(const std::string& n) { return valueOf(kOrientations, n, "orientation mode"); }
const char* toString(ModelScope s) { return nameOf(kScopes, s); }
const char* toString(SceneInput s) { return nameOf(kSceneInputs, s); }
SceneInput sceneInputFromString(const std::string& n) { return valueOf(kSceneInputs, n, "scene input"); }
ModelScope modelScopeFromString(const std::string& n) { return valueOf(kScopes, n, "model scope"); }

void NetworkConfig::validate() const {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("network " + what); };
  const auto in = [&](const char* name, int value, int low, int high) {
    if (value < low || value > high) {
      bad(std::string(name) + " must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " + std::to_string(value));
    }
  };
  if (state_dim != 3 && state_dim != 7) bad("state_dim must be 3 or 7, got " + std::to_string(state_dim));
  in("base_dim", base_dim, 2, 1024);
  in("blocks", blocks, 0, 64);
  in("groups", groups, 1, 64);
  if (kernel < 1 || kernel > 31 || kernel % 2 == 0) bad("kernel must be odd, in [1, 31], got " + std::to_string(kernel));
  if (dim_mults.empty() || dim_mults.size() > 6) bad("dim_mults must have 1 to 6 levels, got " + std::to_string(dim_mults.size()));
  for (int m : dim_mults) in("dim_mults entry", m, 1, 64);
  if (scene_input == SceneInput::DistanceGlobal && architecture != Architecture::EqNet) {
    bad(std::string("scene_input distance-global needs architecture eqnet, got ") + toString(architecture));
  }
  if (scene_input != SceneInput::None) {
    if (!(scene_resolution >= 0.002 && scene_resolution <= 0.1)) {
      bad("scene_resolution must be in [0.002, 0.1] m, got " + std::to_string(scene_resolution));
    }
    if (!(scene_distance_scale > 0 && scene_distance_scale <= 1)) {
      bad("scene_distance_scale must be in (0, 1] m, got " + std::to_string(scene_distance_scale));
    }
  }
  double estimate = 0;  // parameters, roughly: the convolutions' weights
  if (architecture == Architecture::EqNet) {
    estimate = 2.0 * kernel * base_dim * static_cast<double>(base_dim) * (blocks + 1);
  } else {
    int previous = state_dim + 1;
    for (int m : dim_mults) {
      const int channels = m * base_dim;
      if (channels % std::min(groups, channels) != 0) {
        bad("channels " + std::to_string(channels) + " (base_dim " + std::to_string(base_dim) + " x " + std::to_string(m) +
            ") are not a multiple of the GroupNorm groups (" + std::to_string(groups) + ")");
      }
      estimate += 4.0 * kernel * (previous * static_cast<double>(channels) + 3.0 * channels * static_cast<double>(channels));
      previous = channels;
    }
  }
  if (estimate > 5e7) bad("sizes imply about " + std::to_string(static_cast<long long>(estimate)) + " parameters (limit 5e7)");
}

}  // namespace ompl_ddp::model
