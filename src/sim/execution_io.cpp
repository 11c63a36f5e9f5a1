#include "ompl_ddp/sim/execution_io.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ompl_ddp/util/atomic_file.h"
#include "ompl_ddp/util/format.h"

namespace ompl_ddp::sim {

namespace {

constexpr StopReason kStopReasons[] = {StopReason::None,          StopReason::Reached,  StopReason::TimeLimit,
                                       StopReason::PlannerFailed, StopReason::PathDone, StopReason::Stalled,
                                       StopReason::PlanBudget,    StopReason::Error};

}  // namespace

void to_json(nlohmann::json& j, StopReason reason) { j = toString(reason); }

void from_json(const nlohmann::json& j, StopReason& reason) {
  const std::string name = j.get<std::string>();
  for (const StopReason r : kStopReasons) {
    if (name == toString(r)) {
      reason = r;
      return;
    }
  }
  throw std::invalid_argument("unknown stop reason \"" + name + "\"");
}

void to_json(nlohmann::json& j, ReachMode mode) { j = mode == ReachMode::Place ? "place" : "move"; }

void from_json(const nlohmann::json& j, ReachMode& mode) {
  const std::string name = j.get<std::string>();
  if (name != "place" && name != "move") throw std::invalid_argument("unknown reach mode \"" + name + "\" (place, move)");
  mode = name == "place" ? ReachMode::Place : ReachMode::MoveFromHome;
}

nlohmann::json summaryJson(const ExecutionResult& r) {
  nlohmann::json j = r;
  j["real_time_factor"] = r.realTimeFactor();
  j["simulation_real_time_factor"] = r.simulationRealTimeFactor();
  return j;
}

std::string toJson(const ExecutionResult& r, int indent) { return summaryJson(r).dump(indent); }

void writeCsvLog(const std::string& path, const ExecutionResult& result) {
  if (result.log.empty())
    throw std::invalid_argument("writeCsvLog('" + path + "'): the result has no log (set ExecutorOptions::record_log)");
  std::string out = "t";
  for (int i = 1; i <= kPandaDof; ++i) out += ",q" + std::to_string(i);
  for (int i = 1; i <= kPandaDof; ++i) out += ",tau" + std::to_string(i);
  out += ",x,y,z,qx,qy,qz,qw,sx,sy,sz,sqx,sqy,sqz,sqw,contact,contacts,ee_clearance\n";
  out.reserve(out.size() + result.log.size() * 360);
  const auto put = [&out](double v) { out += util::format(",%.9g", v); };
  for (const ExecutionLogRow& row : result.log) {
    out += util::format("%.4f", row.t);
    for (int i = 0; i < kPandaDof; ++i) put(row.q[i]);
    for (int i = 0; i < kPandaDof; ++i) put(row.tau[i]);
    const geometry::Vector7 pose = geometry::toVector(row.tcp);
    for (int i = 0; i < 7; ++i) put(pose[i]);
    for (int i = 0; i < 3; ++i) put(row.setpoint[i]);
    for (const double v : row.setpoint_orientation.coeffs()) put(v);  // x, y, z, w
    out += row.contacts > 0 ? ",1" : ",0";
    out += "," + std::to_string(row.contacts);
    if (std::isfinite(row.ee_clearance)) {
      put(row.ee_clearance);
    } else {
      out += ",inf";
    }
    out += '\n';
  }
  util::writeFileAtomically(path, out);
}

}  // namespace ompl_ddp::sim
