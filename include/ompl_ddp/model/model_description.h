// What a checkpoint was, in a report: its file, a hash of its bytes and its sizes, enough to
// name it and to tell two apart.
#pragma once

#include <cstdint>
#include <string>

#include "ompl_ddp/model/model.h"

namespace ompl_ddp::model {

/// What a checkpoint was: enough to name it in the report and to tell two apart.
struct ModelDescription {
  std::string path;
  std::uint64_t file_hash{0};  ///< FNV-1a of the file's bytes
  std::int64_t parameters{0};
  std::int64_t train_steps{0};
  int diffusion_steps{0};  ///< K
  int base_dim{0};
};
ModelDescription describeModel(const DiffusionModel& model);

}  // namespace ompl_ddp::model
