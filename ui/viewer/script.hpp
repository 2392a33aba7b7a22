#pragma once
// Scripted sessions (`vistf-viewer --script ACTIONS.json`): a JSON array of one-key objects,
// run one per frame, for tests under Xvfb and for reproducible figures. The whole file is
// checked before the window opens, so a typo fails at once with the action's number.
//
//   {"open": "head.nii.gz"}            {"tf": "ct-bone" | "tf.json"}   {"save-tf": "out.json"}
//   {"camera": {"azimuth": 30, "elevation": 20, "zoom": 1.5, "view": "+x", "ortho": false}}
//   {"drag": {"dx": 120, "dy": 0, "button": "left" | "right" | "middle"}}   {"scroll": 2}
//   {"panel": "auto-tf"}               opens that panel section
//   {"set": {"name": "window", "value": 400}}   (names: setting_names(); "progressive": true
//                                      makes a script's camera moves draw coarse frames as the mouse's do)
//   {"run": "auto-tf"}  {"cancel": "auto-tf"}  {"wait": "auto-tf" | "render"}
//   {"frames": 5}  {"resize": [800, 600]}  {"screenshot": "shot.png"}
//   {"expect": {"status": "substring"}}  {"expect": {"error": true}}
//   {"close": true}                    closes the window (cancelling work in progress)
//   {"hover": [x, y]}                  the pointer rests at that window point from now on (tooltips)
//   {"attention": {"fixations": ["a.asc"], "image": "shot.png", "aoi": "aoi.json", "stimulus": "shot.png",
//                  "stimulus-msg": "IMAGE %s", "eye": "dominant", "cutoff": 8}}   the attention tab's
//                                      analysis (without "image": on the 3-D view as it is now)
//   {"rules-paint": {"slice": 12, "at": [column, row], "radius": 4, "erase": false}}   the brush on a
//                                      slice across the rules axis, in voxels; {"rules-click": [x, y]}
//                                      the brush at a window point, as the mouse; {"rules-learn": true},
//                                      {"rules-load": "r.json"}, then {"wait": "rules"}; {"rules-save": "r.json"}
//   {"export-tf": {"format": "vtk", "path": "out.vti", "wait": true}}   the TF tab's Export...: the TF in
//                                      use for slicer-vp, slicer-json, paraview, vtk or niivue; the next action
//                                      waits for it unless "wait" is false (then {"wait": "export"},
//                                      {"cancel": "export"}); --frame-log records its loss under "exports"
//   {"cluster": {"clusters": 4, "som": 8, "epochs": 10, "sample": 1, "mode": "batch", "features": "int,gmag",
//                "seed": 0, "overview": "visibility" | "eq411", "importance": "uniform" | "size" | "w.json",
//                "size-floor": 0.002, "alpha": 0.5, "beta": 0.01}}   the clusters tab's run on the open volume,
//                                      with `vistf cluster`'s options (those not given keep the tab's values);
//                                      then {"wait": "clusters"} or {"cancel": "clusters"};
//                                      {"save-session": "s.json"} saves the session shown
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vistf::viewer {

struct Action {
    std::string kind;     ///< the object's key
    nlohmann::json arg;   ///< its value, checked against the kind
    std::string where;    ///< "ACTIONS.json: action 3" for messages
};

/// Names `{"set": ...}` accepts.
const std::vector<std::string>& setting_names();

/// Parses and checks a script; throws UsageError naming the file and the action.
std::vector<Action> parse_script(const std::string& text, const std::string& name);
std::vector<Action> load_script(const std::filesystem::path& path);

}  // namespace vistf::viewer
