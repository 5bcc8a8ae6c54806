#pragma once
// Shared by `lama grasps` and `lama path` (issue #6): loading a scenario and its part, and printing
// grasp sets as text and JSON.

#include <nlohmann/json.hpp>
#include <string>

#include "engine/model/scenario.h"
#include "planner/pickplace/pickplace.h"

namespace lama::cli {

// The scenario named `file` (a scene or robot file is an InputError: grasping needs both) and the
// index of part `part_name` in it (an unknown part is an InputError naming the known ones).
Scenario LoadPickPlaceScenario(const std::string& file, const std::string& part_name, int* part);

nlohmann::json Box2Json(const spatial::Box2& b, bool polar);
nlohmann::json GsetJson(const pickplace::PrunedGset& g);
nlohmann::json GraspChoiceJson(const pickplace::GraspChoice& c);
nlohmann::json StatsJson(const spatial::IntersectionStats& s);
// "x [-0.1, 0.1] y [0, 0.31]" or "theta [0, 90] deg z [...]".
std::string Box2Text(const spatial::Box2& b, const pickplace::Gset& g);

}  // namespace lama::cli
