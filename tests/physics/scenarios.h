#pragma once
// The shipped scenarios the physics tests run on, loaded once per test program.

#include <string>

#include "engine/model/loader.h"

namespace lama::testing {

// scenarios/rod_on_pin.yaml: the pin clamped in the vise, the rod in the hand, the piston on the
// table.
inline const Scenario& RodOnPin() {
  static const Scenario s =
      LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/rod_on_pin.yaml");
  return s;
}

// scenarios/piston_assembly.yaml: the three parts on the table at the start of the assembly.
inline const Scenario& PistonStart() {
  static const Scenario s =
      LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/piston_assembly.yaml");
  return s;
}

}  // namespace lama::testing
