#include "cli/complete_plan.h"

#include "cli/data_files.h"
#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "llama_runtime/reader/sexpr.h"
#include "planner/assembly/operators.h"
#include "planner/assembly/planner.h"

namespace lama::cli {

CompletePlan CompleteThePlan(const Scenario& scenario, const std::string& scenario_path,
                             const std::string& plan_file) {
  CompletePlan out;
  out.scenario = scenario;
  if (scenario.plan) {
    out.text = "; the assembly plan given in " + scenario_path + "\n";
    for (const AssemblyStep& st : *scenario.plan) out.text += st.form.ToString() + "\n";
    return out;
  }
  const assembly::OperatorLibrary ops =
      assembly::LoadOperators(FindBesideScenario(scenario_path, "operators/assembly_operators.lisp",
                                                 LAMA_DATA_DIR, "the assembly operator file"));
  // A plan the feedback planner can compile: the vise clamps what its PLACE-IN-VISE clamps.
  assembly::PlanOptions options;
  options.clamps_as_compiled = true;
  const assembly::PlanResult planned = assembly::PlanAssembly(scenario, ops, options);
  if (!planned.feasible) throw InfeasibleError("no assembly plan exists: " + planned.reason);
  out.text = "; planned by the Assembly Planner (lama plan --compilable " + scenario_path + ")\n" +
             assembly::FormatPlan(planned);
  out.scenario.plan = ParseAssemblySteps(sexpr::ReadAll(out.text, plan_file), scenario.scene);
  return out;
}

}  // namespace lama::cli
