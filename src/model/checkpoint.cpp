// The one checkpoint format: an .npz archive (stored, CRC-checked) with meta.json and one
// float32 .npy member per tensor. Model files hold the EMA weights used for sampling
// ("weights/<name>"); training-state files add the raw weights, Adam moments and RNG state.
#include <malloc.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include <nlohmann/json.hpp>

#include "ompl_ddp/util/atomic_file.h"
#include "torch_model.h"

namespace ompl_ddp::model {

namespace {

constexpr const char* kFormat = "ompl_ddp checkpoint";

std::vector<std::string> stateLayout(OrientationMode mode) {
  if (mode == OrientationMode::Progress) return {"x", "y", "z"};
  return {"x", "y", "z", "qx", "qy", "qz", "qw"};
}

nlohmann::json infoToJson(const ModelInfo& i) {
  nlohmann::json j;
  j["network"] = {{"architecture", toString(i.network.architecture)},
                  {"state_dim", i.network.state_dim},     {"base_dim", i.network.base_dim},
                  {"dim_mults", i.network.dim_mults},     {"blocks", i.network.blocks},
                  {"kernel", i.network.kernel},           {"groups", i.network.groups},
                  {"mask_channel", i.network.mask_channel}};
  j["train"] = {{"diffusion_steps", i.train.diffusion_steps}, {"batch", i.train.batch},
                {"learning_rate", i.train.learning_rate},     {"ema_decay", i.train.ema_decay},
                {"cond_dropout", i.train.cond_dropout},       {"inpaint_prob", i.train.inpaint_prob},
                {"max_inpaint", i.train.max_inpaint},         {"inpaint_style", "pause"},
                {"pause_both", i.train.pause_both},           {"prediction", toString(i.train.prediction)},
                {"loss_weighting", toString(i.train.loss_weighting)}, {"min_snr_gamma", i.train.min_snr_gamma},
                {"cosine_lr", i.train.cosine_lr},             {"max_free_pause", i.train.max_free_pause},
                {"max_free_pause_start", i.train.max_free_pause_start},
                {"part_prob", i.train.part_prob},             {"min_part", i.train.min_part},
                {"sparse_margin", i.train.sparse_margin},
                {"seed", i.train.seed}};
  j["schedule"] = "cosine";
  j["normalizer"] = {{"offset", std::vector<double>(i.normalizer.offset.data(), i.normalizer.offset.data() + 7)},
                     {"scale", std::vector<double>(i.normalizer.scale.data(), i.normalizer.scale.data() + 7)}};
  j["reward"] = scene::toString(i.reward);
  j["return_scale"] = i.return_scale;
  j["train_length"] = i.train_length;
  j["scene"] = {{"name", i.scene_name}, {"geometry_hash", scene::formatHash(i.scene_hash)}};
  j["steps"] = i.steps;
  j["train_seconds"] = i.train_seconds;
  j["loss"] = i.loss;
  j["parameters"] = i.parameters;
  j["data_file"] = i.data_file;
  j["command"] = i.command;
  j["orientation"] = toString(i.orientation);
  j["state_layout"] = stateLayout(i.orientation);
  return j;
}

ModelInfo infoFromJson(const nlohmann::json& j) {
  ModelInfo i;
  const auto& n = j.at("network");
  // Fields added after the first checkpoints: absent means the value those files were made with.
  i.network.architecture = architectureFromString(n.value("architecture", "unet"));
  i.network.blocks = n.value("blocks", 6);
  i.network.state_dim = n.at("state_dim").get<int>();
  i.network.base_dim = n.at("base_dim").get<int>();
  i.network.dim_mults = n.at("dim_mults").get<std::vector<int>>();
  i.network.kernel = n.at("kernel").get<int>();
  i.network.groups = n.at("groups").get<int>();
  i.network.mask_channel = n.at("mask_channel").get<bool>();
  const auto& t = j.at("train");
  i.train.diffusion_steps = t.at("diffusion_steps").get<int>();
  i.train.batch = t.at("batch").get<int>();
  i.train.learning_rate = t.at("learning_rate").get<double>();
  i.train.ema_decay = t.at("ema_decay").get<double>();
  i.train.cond_dropout = t.at("cond_dropout").get<double>();
  i.train.inpaint_prob = t.at("inpaint_prob").get<double>();
  i.train.max_inpaint = t.at("max_inpaint").get<int>();
  i.train.pause_both = t.value("pause_both", 0.0);  // absent in checkpoints written before the option
  if (t.at("inpaint_style").get<std::string>() != "pause") throw std::invalid_argument("unknown inpaint_style");
  i.train.seed = t.at("seed").get<std::uint64_t>();
  i.train.prediction = predictionFromString(t.value("prediction", "eps"));
  i.train.loss_weighting = lossWeightingFromString(t.value("loss_weighting", "uniform"));
  i.train.min_snr_gamma = t.value("min_snr_gamma", 5.0);
  i.train.cosine_lr = t.value("cosine_lr", false);
  i.train.max_free_pause = t.value("max_free_pause", 0);
  i.train.max_free_pause_start = t.value("max_free_pause_start", 0);
  i.train.part_prob = t.value("part_prob", 0.0);  // absent in checkpoints written before the option
  i.train.min_part = t.value("min_part", 0.2);
  i.train.sparse_margin = t.value("sparse_margin", 0.0);
  i.orientation = orientationModeFromString(j.value("orientation", "model"));
  const auto off = j.at("normalizer").at("offset").get<std::vector<double>>();
  const auto sc = j.at("normalizer").at("scale").get<std::vector<double>>();
  if (off.size() != 7 || sc.size() != 7) throw std::invalid_argument("normalizer needs 7 offsets and 7 scales");
  for (int k = 0; k < 7; ++k) {
    if (!std::isfinite(off[static_cast<std::size_t>(k)]) || !(sc[static_cast<std::size_t>(k)] > 0)) {
      throw std::invalid_argument("normalizer channel " + std::to_string(k) + " is invalid");
    }
    i.normalizer.offset[k] = off[static_cast<std::size_t>(k)];
    i.normalizer.scale[k] = sc[static_cast<std::size_t>(k)];
  }
  if (j.at("schedule").get<std::string>() != "cosine") throw std::invalid_argument("unknown schedule");
  i.reward = scene::rewardTypeFromString(j.at("reward").get<std::string>());
  i.return_scale = j.at("return_scale").get<double>();
  i.train_length = j.at("train_length").get<int>();
  i.scene_name = j.at("scene").at("name").get<std::string>();
  i.scene_hash = std::stoull(j.at("scene").at("geometry_hash").get<std::string>(), nullptr, 16);
  i.steps = j.at("steps").get<std::int64_t>();
  i.train_seconds = j.at("train_seconds").get<double>();
  i.loss = j.at("loss").get<double>();
  i.parameters = j.at("parameters").get<std::int64_t>();
  i.data_file = j.at("data_file").get<std::string>();
  i.command = j.at("command").get<std::string>();
  // Sizes that a network can actually be built with; anything else is a corrupt header.
  const auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  const int dims = static_cast<int>(stateLayout(i.orientation).size());
  if (i.network.state_dim != dims) {
    bad("state_dim " + std::to_string(i.network.state_dim) + " with orientation '" + toString(i.orientation) + "' (needs " +
        std::to_string(dims) + ")");
  }
  if (i.network.blocks < 0 || i.network.blocks > 64) bad("blocks must be in [0, 64]");
  if (!(i.train.min_snr_gamma > 0) || !std::isfinite(i.train.min_snr_gamma)) bad("min_snr_gamma must be positive");
  if (i.network.base_dim < 2 || i.network.base_dim > 1024) bad("base_dim out of range");
  if (i.network.dim_mults.empty() || i.network.dim_mults.size() > 6) bad("dim_mults must have 1..6 entries");
  for (int m : i.network.dim_mults) {
    if (m < 1 || m > 64) bad("dim_mults entries must be in [1, 64]");
  }
  if (i.network.kernel < 1 || i.network.kernel > 31 || i.network.kernel % 2 == 0) bad("kernel must be odd, in [1, 31]");
  if (i.network.groups < 1 || i.network.groups > 64) bad("groups out of range");
  if (i.network.architecture == Architecture::TemporalUnet) {
    for (int m : i.network.dim_mults) {
      const int ch = m * i.network.base_dim;
      if (ch % std::min(i.network.groups, ch) != 0) bad("channels " + std::to_string(ch) + " not divisible by groups");
    }
    if (i.network.base_dim % std::min(i.network.groups, i.network.base_dim) != 0) bad("base_dim not divisible by groups");
  }
  // A bound on the network's size before anything is allocated: a corrupt header must not
  // make the loader build a network of gigabytes.
  double estimate = 0;
  if (i.network.architecture == Architecture::EqNet) {
    const double c = i.network.base_dim;
    estimate = 2.0 * i.network.kernel * c * c * (i.network.blocks + 1);
  } else {
    int previous = i.network.state_dim + 1;
    for (int m : i.network.dim_mults) {
      const double c = static_cast<double>(m) * i.network.base_dim;
      estimate += 4.0 * i.network.kernel * (previous * c + 3.0 * c * c);
      previous = static_cast<int>(c);
    }
  }
  if (estimate > 5e7) bad("network sizes imply about " + std::to_string(static_cast<long long>(estimate)) + " parameters (limit 5e7)");
  if (i.train.diffusion_steps < 1 || i.train.diffusion_steps > 100000) bad("diffusion_steps out of range");
  if (!(i.return_scale > 0) || !std::isfinite(i.return_scale)) bad("return_scale must be positive");
  if (i.train_length < 1 || i.train_length > 4096) bad("train_length out of range");
  return i;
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

void DiffusionModel::checkScene(const scene::Scene& scene) const {
  if (scene.geometryHash() != info_.scene_hash) {
    throw CheckpointError(path_ + ": trained for scene '" + info_.scene_name + "' (geometry " +
                          scene::formatHash(info_.scene_hash) + "), not for scene '" + scene.name + "' (geometry " +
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
