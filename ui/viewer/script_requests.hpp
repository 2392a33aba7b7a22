#pragma once
// What a script action asks of the viewer, as a panel asks it: the same edits to ViewerState
// and the same Requests, which App::handle carries out (the one dispatcher). No window here, so
// that each action's meaning is tested without one. Script pacing (wait, frames, resize,
// screenshot, expect, close), the mouse's own actions (drag, rules-click) and the script-only
// "progressive" setting are the script runner's, not here.
#include <optional>

#include "ui/viewer/script.hpp"
#include "ui/viewer/viewer_state.hpp"

namespace vistf::viewer {

/// What the action may check against but does not change.
struct ScriptContext {
    bool has_volume = false;      ///< a volume is open
    bool has_comparison = false;  ///< a six-variant comparison has finished
    bool cluster_edit_running = false;  ///< a weight edit works on a copy of the session
};

/// The Requests `a` makes after editing `state` as the panel's widgets would; nullopt for the
/// actions listed above. Throws UsageError naming the action when it cannot apply (no session
/// open, an unknown cluster or structure, ...).
std::optional<Requests> requests_for(const Action& a, ViewerState& state, const ScriptContext& context);

}  // namespace vistf::viewer
