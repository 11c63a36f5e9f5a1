// The receding-horizon executor with simple planner callbacks: a straight line in free space,
// a path over scn1's box, and a path straight through it (which must be counted).
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ompl_ddp/geometry/path.h"
#include "ompl_ddp/scene/world.h"
#include "ompl_ddp/sim/execution_io.h"
#include "ompl_ddp/sim/executor.h"
#include "ompl_ddp/sim/simulator.h"
#include "ompl_ddp/util/atomic_file.h"
#include "sim_test_scenes.h"

namespace ompl_ddp::sim {
namespace {

const Eigen::Vector3d kStart(0.4, -0.2, 0.35);  // scn1's "across" query
const Eigen::Vector3d kGoal(0.4, 0.2, 0.35);

std::vector<geometry::Pose> samples(const std::vector<Eigen::Vector3d>& polyline, int states) {
  geometry::Path path;
  for (const Eigen::Vector3d& p : polyline) path.emplace_back(p);
  return geometry::resampleEvenly(path, states);
}

// A diffusion-like planner: `states` time steps on the straight line from the measured pose.
PlanCallback straightLine(int states = 128, int* calls = nullptr) {
  return [states, calls](const PlanRequest& request) {
    if (calls != nullptr) ++*calls;
    PlanResponse response;
    response.path = samples({request.from.position, request.goal.position}, states);
    response.plan_time_ms = 1.5;
    return response;
  };
}

// Straight when the straight segment is free, else up to `height`, across, and down.
PlanCallback overTheBox(const scene::CollisionWorld& world, double height, bool time_indexed) {
  return [&world, height, time_indexed](const PlanRequest& request) {
    const Eigen::Vector3d a = request.from.position, b = request.goal.position;
    std::vector<Eigen::Vector3d> polyline{a};
    if (!world.segmentFree(a, b)) {
      polyline.emplace_back(a.x(), a.y(), std::max(a.z(), height));
      polyline.emplace_back(b.x(), b.y(), std::max(a.z(), height));
    }
    polyline.push_back(b);
    PlanResponse response;
    response.time_indexed = time_indexed;
    if (time_indexed) {
      response.path = samples(polyline, 128);
    } else {
      for (const Eigen::Vector3d& p : polyline) response.path.emplace_back(p);  // waypoints only
    }
    return response;
  };
}

void print(const char* what, const ExecutionResult& r) {
  std::cout << "[ figures ] " << what << ": reached " << r.reached << " (" << toString(r.stop_reason) << ") in "
            << r.time_to_goal_s << " s, replans " << r.replans << ", arm collision steps " << r.arm_collisions
            << ", ee collision steps " << r.ee_collisions << ", ee min clearance " << r.ee_min_clearance
            << " m, path " << r.path_length_m << " m, max tracking error " << r.max_tracking_error_m
            << " m, peak torque " << 100 * r.max_torque_ratio << " %, peak joint speed "
            << 100 * r.max_joint_velocity_ratio << " % of the limit, sim/wall " << r.realTimeFactor()
            << " (simulation alone " << r.simulationRealTimeFactor() << ")\n";
}

TEST(SimExecutor, StraightLineInFreeSpaceReachesTheGoalWithReplanning) {
  Simulator sim(testing::freeScene());
  int calls = 0;
  const ExecutionResult r = execute(sim, straightLine(128, &calls), geometry::Pose(kStart), geometry::Pose(kGoal));
  print("free space, straight line, h = 128, m = 64", r);
  EXPECT_TRUE(r.reached);
  EXPECT_EQ(r.stop_reason, StopReason::Reached);
  EXPECT_LT((r.executed_path.back() - kGoal).norm(), 0.01);
  EXPECT_LT(r.final_goal_distance_m, 0.01);
  // Each plan tracks the first half of a path to the goal, so the distance left halves from
  // 40 cm to under 1 cm: 5 replans measured.
  EXPECT_GE(r.replans, 4);
  EXPECT_LE(r.replans, 8);
  EXPECT_EQ(calls, r.replans + 1);
  EXPECT_EQ(r.plan_time_ms.size(), static_cast<std::size_t>(calls));
  EXPECT_DOUBLE_EQ(r.plan_time_ms.front(), 1.5);  // the planner's own figure is kept
  EXPECT_EQ(r.arm_collisions, 0);
  EXPECT_EQ(r.ee_collisions, 0);
  EXPECT_TRUE(std::isinf(r.ee_min_clearance));
  // The rate is fixed by the first plan (0.1 m/s over its 3.1 mm states, 31.75 Hz): each
  // window of 64 states takes 2 s and covers half the distance left, so the TCP slows down as
  // the goal nears and needs six windows: 10.6 s measured, against 4.0 s for one whole path.
  EXPECT_NEAR(r.state_rate_hz, 0.1 / (0.4 / 127), 1e-3);  // the measured start is off by < 0.1 mm
  EXPECT_GT(r.time_to_goal_s, 8.0);
  EXPECT_LT(r.time_to_goal_s, 13.0);
  EXPECT_NEAR(r.path_length_m, 0.39, 0.03);
  EXPECT_LE(r.max_torque_ratio, 1.0);
  EXPECT_LT(r.max_joint_velocity_ratio, 1.0);
  EXPECT_NEAR(r.sim_time_s, r.time_to_goal_s, 1e-9);
}

// Wall-clock time (label timing): 60-170 times faster than real time was measured here, so
// "faster than real time at all" holds on a loaded machine too.
TEST(SimExecutorTiming, RunsFasterThanRealTime) {
  Simulator sim(testing::freeScene());
  const ExecutionResult r = execute(sim, straightLine(), geometry::Pose(kStart), geometry::Pose(kGoal));
  ASSERT_TRUE(r.reached);
  EXPECT_GT(r.realTimeFactor(), 1.0) << "simulated " << r.sim_time_s << " s in " << r.wall_time_s << " s of wall time";
  EXPECT_GT(r.simulationRealTimeFactor(), 1.0);
}

TEST(SimExecutor, WholePathWithoutReplanning) {
  Simulator sim(testing::freeScene());
  ExecutorOptions options;
  options.replan = false;
  const ExecutionResult r = execute(sim, straightLine(), geometry::Pose(kStart), geometry::Pose(kGoal), options);
  print("free space, one whole path", r);
  EXPECT_TRUE(r.reached);
  EXPECT_EQ(r.replans, 0);
  // The setpoint arrives after 4 s; the TCP, lagging 1.4 cm, crosses the 1 cm ball shortly before.
  EXPECT_NEAR(r.time_to_goal_s, 4.0, 0.3);
}

// A planner that turns the hand: positions on the straight line, orientations slerped by
// progress from the measured TCP's to the goal's.
PlanCallback turningLine() {
  return [](const PlanRequest& request) {
    PlanResponse response;
    response.path = samples({request.from.position, request.goal.position}, 128);
    geometry::orientByProgress(response.path, request.from.orientation, request.goal.orientation);
    return response;
  };
}

TEST(SimExecutor, TracksThePlannedOrientationWhenAskedAndHoldsItOtherwise) {
  const Eigen::Quaterniond q0 = experimentTcpOrientation();
  const Eigen::Quaterniond q1 = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ())) * q0;
  const geometry::Pose start(kStart, q0), goal(kGoal, q1);
  ExecutorOptions options;
  options.record_log = true;
  {
    Simulator sim(testing::freeScene());
    const ExecutionResult held = execute(sim, turningLine(), start, goal, options);
    EXPECT_TRUE(held.reached);
    EXPECT_LT(held.max_turn_rad, 0.05) << "the fixed orientation setpoint let the hand turn";
  }
  options.track_orientation = true;
  Simulator sim(testing::freeScene());
  const ExecutionResult turned = execute(sim, turningLine(), start, goal, options);
  print("free space, turning the hand by 0.6 rad", turned);
  std::cout << "[ figures ] max turn " << turned.max_turn_rad << " rad, max orientation error "
            << turned.max_orientation_error_rad << " rad\n";
  EXPECT_TRUE(turned.reached);
  // Reached once the position is within 1 cm: most of the turn is done by then.
  EXPECT_GT(turned.max_turn_rad, 0.5);
  EXPECT_LT(turned.max_turn_rad, 0.65);
  EXPECT_LT(turned.max_orientation_error_rad, 0.12);  // 0.091 rad measured: 10 Nm/rad lags the turn
  const ExecutionLogRow& last = turned.log.back();
  EXPECT_LT(geometry::rotationAngle(last.setpoint_orientation, last.tcp.orientation), 0.1);
  EXPECT_GT(geometry::rotationAngle(last.setpoint_orientation, q0), 0.5);
}

TEST(SimExecutor, GeometricPathsAreTimeParameterisedAtTheSpeed) {
  Simulator sim(testing::freeScene());
  const scene::CollisionWorld world(testing::freeScene());
  ExecutorOptions options;
  options.replan = false;
  options.speed_mps = 0.2;
  // Two waypoints only: resampled at 5 mm and streamed so the setpoint moves at 0.2 m/s.
  const ExecutionResult r =
      execute(sim, overTheBox(world, 0.55, false), geometry::Pose(kStart), geometry::Pose(kGoal), options);
  print("free space, geometric 2-point path at 0.2 m/s", r);
  EXPECT_TRUE(r.reached);
  EXPECT_NEAR(r.time_to_goal_s, 2.0, 0.2);
}

TEST(SimExecutor, Scn1OverTheBoxReachesTheGoalWithoutCollisions) {
  for (bool time_indexed : {true, false}) {
    Simulator sim(testing::scn1());
    ExecutorOptions options;
    options.time_limit_s = 30.0;
    const ExecutionResult r = execute(sim, overTheBox(sim.world(), 0.55, time_indexed), geometry::Pose(kStart),
                                      geometry::Pose(kGoal), options);
    print(time_indexed ? "scn1, over the box (time-indexed, 128 states)" : "scn1, over the box (waypoints, RRT-like)", r);
    EXPECT_TRUE(r.reached);
    EXPECT_EQ(r.arm_collisions, 0);
    EXPECT_EQ(r.ee_collisions, 0);
    EXPECT_GT(r.ee_min_clearance, 0.05);  // the TCP passes 10 cm above the top, 10 cm beside the faces
    EXPECT_GT(r.path_length_m, 0.75);     // up 0.2, across 0.4, down 0.2
    EXPECT_LE(r.max_torque_ratio, 1.0);
  }
}

TEST(SimExecutor, Scn1StraightThroughTheBoxIsCounted) {
  // Solid box: the hand is stopped at the face and pushes against it until the time limit.
  {
    Simulator sim(testing::scn1());
    ExecutorOptions options;
    options.time_limit_s = 6.0;
    const ExecutionResult r = execute(sim, straightLine(), geometry::Pose(kStart), geometry::Pose(kGoal), options);
    print("scn1, straight through a solid box", r);
    EXPECT_FALSE(r.reached);
    EXPECT_EQ(r.stop_reason, StopReason::TimeLimit);
    EXPECT_GT(r.arm_collisions, 1000);
    EXPECT_LT(r.ee_min_clearance, 0.03);
    EXPECT_LE(r.max_torque_ratio, 1.0);
  }
  // Ghost box: the path is executed through it and every step inside is counted.
  {
    PandaModelOptions model;
    model.solid_obstacles = false;
    Simulator sim(testing::scn1(), model);
    const ExecutionResult r = execute(sim, straightLine(), geometry::Pose(kStart), geometry::Pose(kGoal));
    print("scn1, straight through a ghost box", r);
    EXPECT_TRUE(r.reached);
    EXPECT_GT(r.arm_collisions, 1500);  // the hand spends > 1.5 s of the 4 s inside
    EXPECT_GT(r.ee_collisions, 1500);   // the TCP crosses 0.2 m of box at 0.1 m/s
    EXPECT_LT(r.ee_min_clearance, -0.04);
  }
}

TEST(SimExecutor, StopsAfterRepeatedPlannerFailures) {
  Simulator sim(testing::freeScene());
  int calls = 0;
  const PlanCallback failing = [&calls](const PlanRequest&) {
    ++calls;
    return PlanResponse{};
  };
  const ExecutionResult r = execute(sim, failing, geometry::Pose(kStart), geometry::Pose(kGoal));
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.stop_reason, StopReason::PlannerFailed);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(r.planner_failures, 3);
}

TEST(SimExecutor, WritesJsonAndAFullCsvLog) {
  Simulator sim(testing::scn1());
  ExecutorOptions options;
  options.record_log = true;
  options.time_limit_s = 1.5;
  const ExecutionResult r = execute(sim, straightLine(), geometry::Pose(kStart), geometry::Pose(kGoal), options);
  ASSERT_EQ(r.log.size(), static_cast<std::size_t>(r.control_steps));

  const nlohmann::json j = nlohmann::json::parse(toJson(r));
  for (const char* key : {"reached", "arm_collisions", "ee_collisions", "ee_min_clearance", "replans", "sim_time_s",
                          "wall_time_s", "plan_time_ms", "executed_path", "time_to_goal_s", "path_length_m",
                          "real_time_factor"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["reached"].get<bool>(), false);
  EXPECT_TRUE(j["time_to_goal_s"].is_null());
  EXPECT_EQ(j["arm_collisions"].get<int>(), r.arm_collisions);
  EXPECT_EQ(j["executed_path"].size(), r.executed_path.size());
  EXPECT_EQ(j["executed_path"][0].size(), 3u);
  EXPECT_EQ(j["plan_time_ms"].size(), r.plan_time_ms.size());

  ompl_ddp::testing::TempDir dir("sim_executor_log");
  const std::string path = dir.file("run.csv");
  writeCsvLog(path, r);
  std::istringstream csv(util::readFile(path));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,q1,q2,q3,q4,q5,q6,q7,tau1,", 0), 0u) << header;
  EXPECT_NE(header.find(",x,y,z,qx,qy,qz,qw,sx,sy,sz,sqx,sqy,sqz,sqw,contact,contacts,ee_clearance"), std::string::npos);
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), std::count(header.begin(), header.end(), ','));
  }
  EXPECT_EQ(rows, r.log.size());
  ExecutionResult no_log = r;
  no_log.log.clear();
  EXPECT_THROW(writeCsvLog(path, no_log), std::invalid_argument);
}

TEST(SimExecutor, RejectsBadOptionsNamingThem) {
  Simulator sim(testing::freeScene());
  ExecutorOptions options;
  options.track_states = 0;
  try {
    execute(sim, straightLine(), geometry::Pose(kStart), geometry::Pose(kGoal), options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("track_states"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ompl_ddp::sim
