// The arm along a run for the viewer page: the Panda's joint positions from the run's log.
#include "ompl_ddp/run/arm_frames.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "ompl_ddp/sim/kinematics.h"
#include "ompl_ddp/util/atomic_file.h"

namespace ompl_ddp::run {

namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

}  // namespace

nlohmann::json armFrames(const std::string& file, int max_frames) {
  if (max_frames < 2) bad("max_frames must be >= 2");
  const std::string text = util::readFile(file);
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,q1,q2,q3,q4,q5,q6,q7,", 0) != 0) {
    bad(file + ": not a `ddp run --log` file (its header starts \"t,q1,...,q7,\")");
  }
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (!line.empty()) rows.push_back(line);
  }
  if (rows.empty()) bad(file + ": no rows");
  const std::size_t k = (rows.size() + static_cast<std::size_t>(max_frames) - 1) / static_cast<std::size_t>(max_frames);
  json t = json::array(), arm = json::array();
  for (std::size_t r = 0; r < rows.size(); r += k) {
    std::istringstream cells(rows[r]);
    std::string cell;
    std::vector<double> v;
    for (int c = 0; c < 8 && std::getline(cells, cell, ','); ++c) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || !std::isfinite(x)) bad(file + ": row " + std::to_string(r + 2) + ": column " + std::to_string(c + 1) + " is not a number");
      v.push_back(x);
    }
    if (v.size() != 8) bad(file + ": row " + std::to_string(r + 2) + ": fewer than 8 columns");
    sim::Vector7d q;
    for (int i = 0; i < 7; ++i) q[i] = v[static_cast<std::size_t>(i + 1)];
    const sim::PandaFrames f = sim::pandaFrames(q);
    std::vector<float> points{0.f, 0.f, 0.f};
    for (const auto& joint : f.joint) {
      points.insert(points.end(), {float(joint.translation().x()), float(joint.translation().y()), float(joint.translation().z())});
    }
    for (const auto* frame : {&f.flange, &f.tcp}) {
      points.insert(points.end(), {float(frame->translation().x()), float(frame->translation().y()), float(frame->translation().z())});
    }
    t.push_back(v[0]);
    arm.push_back(points);
  }
  return {{"t", t}, {"arm", arm}, {"rows", rows.size()}, {"every", k}};
}

}  // namespace ompl_ddp::run
