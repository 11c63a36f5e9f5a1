// The arm along a simulated run, for the viewer page (view/viewer.h): from the rows of a
// `ddp run --log` CSV (time, seven joint angles, ...), the base, the seven joints, the flange and
// the TCP by the project's Panda kinematics.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ompl_ddp::run {

/// {"t": [...], "arm": [[x y z of base, joints, flange, tcp]...], "rows": N, "every": k}: every
/// k-th row with k = ceil(rows / max_frames), so that a long log stays a small page. Throws
/// std::invalid_argument for max_frames < 2 or a file that is not a run log (naming the file,
/// the row and the column).
nlohmann::json armFrames(const std::string& log_csv, int max_frames);

}  // namespace ompl_ddp::run
