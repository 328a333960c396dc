#pragma once
// POST /api/tune/servo|ground|friction (docs/studio.md): a JSON object of the command's options
// (`bipedsim tune RIG --kp 1 --max-overshoot 5` is {"kp": 1, "max_overshoot": 5}; '-' written
// '_', as the Python module's keywords) parsed into the rig, its requirements and --auto, run by
// the library's run_or_tune, answered with tune_json (what --json prints) plus the response's
// samples and, for the servo, the Bode table.
#include <optional>
#include <string_view>
#include <variant>

#include "analysis/auto_tune.hpp"
#include "io/csv.hpp"
#include "io/json.hpp"

namespace bipedsim::studio {

/// A request's rig integration may take at most this many steps (duration / dt): the paper's
/// rigs take 2e4 at most; the bound keeps one request from holding a server thread for hours.
inline constexpr double kMaxTuneSteps = 2e6;
/// --auto's search may simulate at most this many times (its default is 150).
inline constexpr int kMaxTuneEvaluations = 1000;

template <class Rig, class Requirements>
struct RigRequest {
  Rig rig;
  Requirements requirements;
  std::optional<AutoTuneOptions> automatic;  ///< "auto": true
  int max_points = 2000;                     ///< samples of the response sent (rows_to_draw)
};
using TuneRequest = std::variant<RigRequest<ServoRig, ServoRequirements>,
                                 RigRequest<GroundRig, GroundRequirements>,
                                 RigRequest<FrictionRig, FrictionRequirements>>;

/// `rig` is "servo", "ground" or "friction" (else Refusal(404)); a field that is unknown or of
/// the wrong type is Refusal(400). The rig's own checks (a negative gain, ...) happen when it
/// runs, as InputErrors.
TuneRequest parse_tune_request(std::string_view rig, const Json& body);

/// tune_json of the run, plus "response" {"value_column", "time_s", "value", every other column}
/// reduced to about max_points rows that keep every peak (report/figure_data's rows_to_draw),
/// plus, for the servo, "bode" {omega_rad_s, freq_hz, L_mag_db, ...: arrays}. Throws InputError;
/// `control` watches and stops the search of "auto" (AutoTuneCancelled).
Json run_tune_request(const TuneRequest& request, const AutoTuneControl& control = {});

/// The columns of `table` at `rows` (all rows when empty), one array a column.
Json columns_json(const CsvTable& table, const std::vector<std::size_t>& rows = {});

}  // namespace bipedsim::studio
