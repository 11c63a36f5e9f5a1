// The one checkpoint format: an .npz archive (stored, CRC-checked) with meta.json and one
// float32 .npy member per tensor. Model files hold the EMA weights used for sampling
// ("weights/<name>"); training-state files add the raw weights, Adam moments and RNG state.
#include <malloc.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include <nlohmann/json.hpp>

#include "ompl_ddp/model/model_json.h"
#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/format.h"
#include "torch_model.h"

namespace ompl_ddp::model {

namespace {

constexpr const char* kFormat = "ompl_ddp checkpoint";

std::vector<std::string> stateLayout(OrientationMode mode) {
  if (mode == OrientationMode::Progress) return {"x", "y", "z"};
  return {"x", "y", "z", "qx", "qy", "qz", "qw"};
}

// The keys beside the field lists: constants this build reads only with their one value, and
// the state layout that follows from the orientation mode.
nlohmann::json infoToJson(const ModelInfo& info) {
  nlohmann::json j = info;
  j["train"]["inpaint_style"] = "pause";
  j["schedule"] = "cosine";
  j["state_layout"] = stateLayout(info.orientation);
  return j;
}

ModelInfo infoFromJson(const nlohmann::json& j) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (j.at("schedule").get<std::string>() != "cosine") bad("unknown schedule");
  if (j.at("train").at("inpaint_style").get<std::string>() != "pause") bad("unknown inpaint_style");
  const ModelInfo info = j.get<ModelInfo>();
  // Sizes that a network can actually be built with; anything else is a corrupt header.
  const int dims = static_cast<int>(stateLayout(info.orientation).size());
  if (info.network.state_dim != dims) {
    bad("state_dim " + std::to_string(info.network.state_dim) + " with orientation '" + toString(info.orientation) + "' (needs " +
        std::to_string(dims) + ")");
  }
  info.network.validate();
  for (int k = 0; k < 7; ++k) {
    if (!std::isfinite(info.normalizer.offset[k]) || !(info.normalizer.scale[k] > 0)) {
      bad("normalizer channel " + std::to_string(k) + " is invalid");
    }
  }
  if (!(info.train.min_snr_gamma > 0) || !std::isfinite(info.train.min_snr_gamma)) bad("min_snr_gamma must be positive");
  if (info.train.diffusion_steps < 1 || info.train.diffusion_steps > 100000) bad("diffusion_steps out of range");
  if (!(info.return_scale > 0) || !std::isfinite(info.return_scale)) bad("return_scale must be positive");
  if (info.train_length < 1 || info.train_length > 4096) bad("train_length out of range");
  return info;
}

torch::Tensor toCpuFloat(const torch::Tensor& t) { return t.detach().to(torch::kCPU, torch::kFloat32).contiguous(); }

}  // namespace

NamedTensors namedParameters(torch::nn::Module& module) {
  NamedTensors out;
  for (const auto& item : module.named_parameters(true)) out[item.key()] = item.value();
  return out;
}

void writeCheckpoint(const std::string& path, const std::string& kind, const ModelInfo& info,
                     const std::map<std::string, torch::Tensor>& tensors, const std::string& extra_json) {
  nlohmann::json meta;
  meta["format"] = kFormat;
  meta["format_version"] = kCheckpointFormatVersion;
  meta["kind"] = kind;
  meta["info"] = infoToJson(info);
  meta["extra"] = nlohmann::json::parse(extra_json);
  data::NpzMembers members;
  members["meta.json"] = meta.dump(2);
  for (const auto& [name, tensor] : tensors) {
    const torch::Tensor t = tensor.scalar_type() == torch::kUInt8 ? tensor.contiguous().cpu() : toCpuFloat(tensor);
    data::NpyArray a;
    a.dtype = t.scalar_type() == torch::kUInt8 ? "|u1" : "<f4";
    for (auto d : t.sizes()) a.shape.push_back(d);
    a.bytes.assign(static_cast<const char*>(t.data_ptr()), static_cast<std::size_t>(t.numel()) * t.element_size());
    members[name + ".npy"] = data::encodeNpy(a);
  }
  util::writeFileAtomically(path, data::encodeNpz(members));
}

RawCheckpoint readCheckpoint(const std::string& path, const std::string& expected_kind) {
  std::string bytes;
  try {
    bytes = util::readFile(path);
  } catch (const std::runtime_error&) {
    throw CheckpointError(path + ": cannot open checkpoint (missing or unreadable)");
  }
  return parseCheckpoint(bytes, path, expected_kind);
}

RawCheckpoint parseCheckpoint(const std::string& bytes, const std::string& path, const std::string& expected_kind) {
  RawCheckpoint ck;
  try {
    ck.members = data::decodeNpz(bytes, path);
  } catch (const data::FormatError& e) {
    throw CheckpointError(std::string(e.what()) + " (not an ompl_ddp checkpoint, or truncated)");
  }
  const auto it = ck.members.find("meta.json");
  if (it == ck.members.end()) throw CheckpointError(path + ": no meta.json: not an ompl_ddp checkpoint");
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(it->second);
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(path + ": meta.json is not valid JSON: " + e.what());
  }
  try {
    if (meta.value("format", "") != kFormat) throw CheckpointError(path + ": not an ompl_ddp checkpoint (format field)");
    const int version = meta.at("format_version").get<int>();
    if (version != kCheckpointFormatVersion) {
      throw CheckpointError(path + ": checkpoint format version " + std::to_string(version) + ", this build reads " +
                            std::to_string(kCheckpointFormatVersion));
    }
    ck.kind = meta.at("kind").get<std::string>();
    if (ck.kind != expected_kind) {
      throw CheckpointError(path + ": is a " + ck.kind + " file, expected a " + expected_kind + " file" +
                            (ck.kind == "training-state" ? " (pass the model file, not its .train state)" : ""));
    }
    const auto layout = meta.at("info").at("state_layout").get<std::vector<std::string>>();
    const auto mode = orientationModeFromString(meta.at("info").value("orientation", "model"));
    if (layout != stateLayout(mode)) {
      throw CheckpointError(path + ": state layout " + nlohmann::json(layout).dump() + " differs from this build's " +
                            nlohmann::json(stateLayout(mode)).dump() + " for orientation '" + toString(mode) + "'");
    }
    ck.info = infoFromJson(meta.at("info"));
    ck.extra_json = meta.value("extra", nlohmann::json::object()).dump();
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(path + ": meta.json: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw CheckpointError(path + ": meta.json: " + e.what());
  } catch (const std::out_of_range& e) {
    throw CheckpointError(path + ": meta.json: " + e.what());
  }
  return ck;
}

torch::Tensor loadTensor(const RawCheckpoint& ck, const std::string& path, const std::string& name,
                         const std::vector<std::int64_t>& shape) {
  const auto it = ck.members.find(name + ".npy");
  if (it == ck.members.end()) throw CheckpointError(path + ": missing tensor '" + name + "'");
  data::NpyArray a;
  try {
    a = data::decodeNpy(it->second, path + ": " + name);
  } catch (const data::FormatError& e) {
    throw CheckpointError(e.what());
  }
  if (a.shape != shape) {
    std::string want, got;
    for (auto d : shape) want += std::to_string(d) + " ";
    for (auto d : a.shape) got += std::to_string(d) + " ";
    throw CheckpointError(path + ": tensor '" + name + "' has shape [ " + got + "], the network needs [ " + want + "]");
  }
  if (a.dtype == "|u1") {
    return torch::from_blob(const_cast<char*>(a.bytes.data()), shape, torch::kUInt8).clone();
  }
  if (a.dtype != "<f4") throw CheckpointError(path + ": tensor '" + name + "' is not float32");
  torch::Tensor t = torch::from_blob(const_cast<char*>(a.bytes.data()), shape, torch::kFloat32).clone();
  if (!torch::isfinite(t).all().item<bool>()) throw CheckpointError(path + ": tensor '" + name + "' holds NaN or infinite values");
  return t;
}

void loadParameters(const RawCheckpoint& ck, const std::string& path, const std::string& prefix, torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (auto& item : module.named_parameters(true)) {
    const auto sizes = item.value().sizes();
    const torch::Tensor t = loadTensor(ck, path, prefix + item.key(), std::vector<std::int64_t>(sizes.begin(), sizes.end()));
    item.value().copy_(t.to(item.value().device()));
  }
}

void tuneAllocator() {
  static const bool done = [] {
    const char* off = std::getenv("OMPL_DDP_NO_MALLOPT");
    if (off != nullptr && std::strcmp(off, "0") != 0) return true;
    mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
    return true;
  }();
  (void)done;
}

DiffusionModel::DiffusionModel(std::string path, ModelInfo info, std::shared_ptr<Impl> impl)
    : path_(std::move(path)),
      info_(std::move(info)),
      schedule_(NoiseSchedule::cosine(info_.train.diffusion_steps)),
      impl_(std::move(impl)) {}

std::shared_ptr<const DiffusionModel> DiffusionModel::load(const std::string& path, const std::string& device) {
  tuneAllocator();
  RawCheckpoint ck = readCheckpoint(path, "model");
  auto impl = std::make_shared<Impl>();
  try {
    impl->device = torch::Device(device);
  } catch (const c10::Error&) {
    throw CheckpointError("unknown torch device \"" + device + "\" (use cpu or cuda:N)");
  }
  impl->net = makeDenoiser(ck.info.network);
  loadParameters(ck, path, "weights/", *impl->net);
  impl->net->to(impl->device);
  impl->net->eval();
  ck.info.parameters = parameterCount(*impl->net);
  return std::make_shared<const DiffusionModel>(path, ck.info, impl);
}

double DiffusionModel::flopsPerPath(int states) const {
  if (states < 1) throw std::invalid_argument("flopsPerPath: states must be >= 1, got " + std::to_string(states));
  double flops = 0;
  for (const auto& m : impl_->net->modules(false)) {
    if (const auto* conv = m->as<torch::nn::Conv1dImpl>()) {
      const auto& o = conv->options;
      flops += 2.0 * static_cast<double>(o.out_channels()) * static_cast<double>(o.in_channels() / o.groups()) *
               static_cast<double>((*o.kernel_size())[0]) * states;
    } else if (const auto* up = m->as<torch::nn::ConvTranspose1dImpl>()) {
      const auto& o = up->options;
      flops += 2.0 * static_cast<double>(o.out_channels() / o.groups()) * static_cast<double>(o.in_channels()) *
               static_cast<double>((*o.kernel_size())[0]) * states;
    } else if (const auto* linear = m->as<torch::nn::LinearImpl>()) {
      flops += 2.0 * static_cast<double>(linear->options.in_features()) * static_cast<double>(linear->options.out_features());
    }
  }
  return flops;
}

void DiffusionModel::checkScene(const scene::Scene& scene) const {
  if (info_.scene.scope == ModelScope::Workspace) {
    // The training workspace is the box the normaliser maps to [-1, 1].
    const Eigen::Vector3d lo = info_.normalizer.offset.head<3>() - info_.normalizer.scale.head<3>();
    const Eigen::Vector3d hi = info_.normalizer.offset.head<3>() + info_.normalizer.scale.head<3>();
    constexpr double kTolerance = 1e-9;
    if ((scene.workspace_min.array() < lo.array() - kTolerance).any() || (scene.workspace_max.array() > hi.array() + kTolerance).any()) {
      const auto box = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return util::format("x [%g, %g], y [%g, %g], z [%g, %g]", a.x(), b.x(), a.y(), b.y(), a.z(), b.z());
      };
      throw CheckpointError(path_ + ": plans in scenes inside the workspace it was trained on (" + box(lo, hi) + "); scene '" +
                            scene.name + "' from " + scene.source + " has the workspace " +
                            box(scene.workspace_min, scene.workspace_max));
    }
    return;
  }
  if (scene.geometryHash() != info_.scene.geometry_hash) {
    throw CheckpointError(path_ + ": trained for scene '" + info_.scene.name + "' (geometry " +
                          scene::formatHash(info_.scene.geometry_hash) + "), not for scene '" + scene.name + "' (geometry " +
                          scene::formatHash(scene.geometryHash()) + ") from " + scene.source);
  }
}

ModelInfo readModelInfo(const std::string& path) {
  std::string bytes;
  try {
    bytes = util::readFile(path);
  } catch (const std::runtime_error&) {
    throw CheckpointError(path + ": cannot open checkpoint (missing or unreadable)");
  }
  return parseModelInfo(bytes, path);
}

ModelInfo parseModelInfo(const std::string& bytes, const std::string& path) {
  const RawCheckpoint ck = parseCheckpoint(bytes, path, "model");
  // Build the network to check that every weight is present with its shape.
  const Denoiser net = makeDenoiser(ck.info.network);
  loadParameters(ck, path, "weights/", *net);
  ModelInfo info = ck.info;
  info.parameters = parameterCount(*net);
  return info;
}

}  // namespace ompl_ddp::model
