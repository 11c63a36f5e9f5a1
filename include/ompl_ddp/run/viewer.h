// `ddp view`: one self-contained HTML page (three.js inlined, no server, no network) that draws a
// scene's workspace and obstacles, `ddp plan --json` results (the chosen path and all n samples,
// valid and invalid told apart), OMPL planners' solution paths from `ddp bench --paths`, and
// `ddp run --json` results (the executed TCP path, contact
// points, and the arm from the run's CSV log at a time slider with play/pause), each toggled on
// and off, with orbit, zoom, and the hand's orientation as small frames along a path.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::run {

struct ViewerRun {
  std::string label;
  nlohmann::json result;  ///< `ddp run --json`
  std::string log_csv;    ///< its `--log` file (optional: without it no arm is drawn)
};

struct ViewerContent {
  scene::Scene scene;
  std::vector<std::pair<std::string, nlohmann::json>> plans;  ///< label, `ddp plan --json`
  std::vector<ViewerRun> runs;
  std::vector<std::pair<std::string, nlohmann::json>> benches;  ///< label, `ddp bench --paths`
  /// Arm poses kept from a run's log: every k-th row with k = ceil(rows / max_frames).
  int max_frames{600};
};

/// What the page draws, as JSON. Throws std::invalid_argument naming the file and field of a
/// plan or run result that lacks what the page needs, or a log that is not a `ddp run` CSV.
nlohmann::json viewerData(const ViewerContent& content);

/// Counts the page reports when it has drawn (its `data-ready` attribute): obstacles, paths
/// (chosen paths, samples and executed paths), runs.
struct ViewerCounts {
  int obstacles{0};
  int paths{0};
  int runs{0};
};
ViewerCounts viewerCounts(const nlohmann::json& data);

/// Writes the page (atomically). `three_dir` holds three.min.js and
/// examples/js/controls/OrbitControls.js (Debian's libjs-three: /usr/share/javascript/three).
void writeViewer(const std::string& path, const nlohmann::json& data,
                 const std::string& three_dir = "/usr/share/javascript/three");

}  // namespace ompl_ddp::run
