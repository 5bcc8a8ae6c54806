#pragma once
// The execution trace: one record per motion (issue #4), written as JSON lines for the validation
// step (docs/llama.md, "Trace format").
//
// A record holds the statement's source location and text, LOCAL-REF as resolved, the request in
// robot axis coordinates (goals, servos, stop condition on T's force channels), the axis readings
// at the start and the end, the termination (POSITION, FORCE, TIME), the force readings at the end
// and, only when the robot is a simulator, the contacts that actually occurred under
// "ground_truth" - which the program never sees.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/common/source_location.h"
#include "engine/model/robot_model.h"
#include "robots/robot.h"

namespace lama::llama {

struct MotionRecord {
  int index = 0;  // 1-based, in execution order
  SourceLocation source;
  std::string statement;       // the CHANGE / MOVE / SIMULT form as written (upper-cased)
  std::string local_ref_axes;  // LOCAL-REF's axes in T, "(+X +Y +Z)"
  Eigen::Vector3d local_ref_origin = Eigen::Vector3d::Zero();  // in T (in)
  MotionRequest request;
  MotionResult result;
  bool has_ground_truth = false;
  std::vector<ObservedContact> contacts;   // ground truth
  std::vector<RigidTransform> part_poses;  // ground truth at the motion's end, in scene order
};

class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void OnMotion(const MotionRecord& record) = 0;
};

// The record as a JSON object; axes the robot does not have are left out.
nlohmann::json ToJson(const MotionRecord& record, const RobotModel& robot);
nlohmann::json ToJson(const ForceCondition& condition);
nlohmann::json AxesToJson(const AxisValues& axes, const RobotModel& robot);

// Collects the records as JSON lines in memory (the CLI writes them to a file whole at the end).
class JsonLinesTrace : public TraceSink {
 public:
  explicit JsonLinesTrace(const RobotModel& robot) : robot_(robot) {}
  void OnMotion(const MotionRecord& record) override;
  const std::string& text() const { return text_; }
  int records() const { return records_; }

 private:
  const RobotModel& robot_;
  std::string text_;
  int records_ = 0;
};

}  // namespace lama::llama
