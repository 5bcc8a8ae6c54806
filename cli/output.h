#pragma once
// Shared printing helpers for the CLI: JSON for models, and writing result files whole or not at
// all.

#include <nlohmann/json.hpp>
#include <string>

#include "engine/common/atomic_file.h"
#include "engine/geometry/part.h"
#include "engine/geometry/rigid_transform.h"
#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"

namespace lama::cli {

nlohmann::json ToJson(const Eigen::Vector3d& v);
nlohmann::json RotationToJson(const Eigen::Matrix3d& R);  // 3x3, row-major
nlohmann::json PoseToJson(const RigidTransform& X);       // {position, rotation, angles_deg}
nlohmann::json PartToJson(const Part& part, const SceneModel* scene);
nlohmann::json SceneToJson(const SceneModel& scene);
nlohmann::json RobotToJson(const RobotModel& robot);

// Refuses (InputError naming `flag`) an output directory that exists as something else, such as a
// regular file; a missing directory is created by the command (with its parents).
void CheckOutputDirectory(const std::string& flag, const std::string& dir);

// engine/common/atomic_file.h
using lama::WriteFileAtomically;

}  // namespace lama::cli
