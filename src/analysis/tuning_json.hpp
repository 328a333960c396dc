#pragma once
// The tuning rigs, their requirements, automatic tuning and frequency response as JSON: the
// objects `bipedsim tune ... --json` prints and Python's tune_* return.
#include <vector>

#include "analysis/auto_tune.hpp"
#include "analysis/frequency_response.hpp"
#include "io/json.hpp"

namespace bipedsim {

Json to_json(const PidGains& g);
Json to_json(const std::vector<RequirementCheck>& checks);
Json to_json(const Margins& m);
Json to_json(const FrequencyResponse& f);
/// The margin set's requirements: name, limit, worst_value, slack (limit - worst_value), where
/// (the corner), pass; and cost, worst_cost, worst_cost_where.
Json to_json(const MarginReport& m);
Json to_json(const AutoTuneReport& r);
/// The JSON objects of the tune commands: rig, gains, parameters, integrator, the metrics (named
/// as in docs/tuning.md), requirements, pass.
Json servo_json(const ServoRig& rig, const ServoRigResult& r, const ServoRequirements& q);
Json ground_json(const GroundRig& rig, const GroundRigResult& r, const GroundRequirements& q);
Json friction_json(const FrictionRig& rig, const FrictionRigResult& r,
                   const FrictionRequirements& q);

/// Exactly what `bipedsim tune RIG --json` prints for a run (run_or_tune): the rig's object
/// above, the servo's frequency_response (of `f`, servo_frequency_response(run.rig)) and, when
/// --auto searched, "auto".
Json tune_json(const RigRun<ServoRig, ServoRigResult>& run, const ServoRequirements& q,
               const FrequencyResponse& f);
Json tune_json(const RigRun<GroundRig, GroundRigResult>& run, const GroundRequirements& q);
Json tune_json(const RigRun<FrictionRig, FrictionRigResult>& run, const FrictionRequirements& q);

}  // namespace bipedsim
