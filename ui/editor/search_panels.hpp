// The editor's search-debugging panels (issue 7 items 5, 6, 8): the search tree, the
// hybrid-state inspector, the roadmap inspector, the plots and the step log, and the viewport
// overlays they own (roadmaps coloured by road type or component, the selected roadmap node's
// configuration as a ghost, the bodies of a constraint list highlighted).
//
// Each panel draws its contents into the ImGui window or child region the caller has begun
// (the editor's layout owns windows, sizes and collapsing); it reads one snapshot and the
// shared Selection, and asks for planner work only by appending commands to `out`. Nothing
// here blocks or touches the planner.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "session/session.hpp"

namespace asymov::ui {

/// What the panels and the viewport agree on; owned by the editor, one per window.
struct Selection {
  int state = -1;    ///< search-tree state shown in the viewport and inspector
  int roadmap = -1;  ///< roadmap of the selected node, or -1
  int node = -1;     ///< selected roadmap node (its configuration shows as a ghost)
  std::string body;  ///< selected body (outliner, click in the viewport), or ""
  std::vector<std::string> highlight;  ///< bodies the inspector asks to highlight
  bool roadmaps_shown = true;          ///< the "toggle-roadmaps" switch
  std::vector<char> roadmap_visible;   ///< per roadmap (grows with the snapshot; 1 = shown)
  scene::ColorBy color_by = scene::ColorBy::Component;
  bool follow_newest = true;  ///< the tree keeps the newest state selected while running
};

/// Commands the panels want sent to the session.
struct PanelOutput {
  std::vector<Command> commands;
  bool frame_selection = false;  ///< the user asked to frame what was selected
};

/// Rows of states, indented by depth along their parent chain, coloured by status (front,
/// expanded/closed, with pending actions, goal, on the final plan), with a filter; clicking a
/// row selects the state (and asks the worker for its detail).
void search_tree_panel(const Snapshot& s, Selection& sel, PanelOutput& out);

/// The selected state: status, h and g; symbolic facts with the changes from the parent; the
/// `on` facts; each robot's geometric position (roadmap, node) and each object's support or
/// carrier; per robot its last motion's accessibility list and constraint list (hovering a
/// constraint list highlights its bodies); pending actions and why each is not applicable.
void inspector_panel(const Snapshot& s, Selection& sel, PanelOutput& out);

/// Per roadmap: nodes, edges, components; visibility toggles; colour by road type or by
/// component; a node index field that selects a node (shown as a ghost in the viewport).
void roadmap_panel(const Snapshot& s, Selection& sel, PanelOutput& out);

/// Front size, roadmap nodes and components, and time per step, over the search.
void plots_panel(const Snapshot& s);

/// The planner's events, newest last, with a text filter; auto-scrolls while at the bottom.
void log_panel(const Snapshot& s);

/// The viewport overlays of the selection. Keeps per-roadmap caches (components, geometry)
/// and rebuilds a roadmap's geometry only when its node or edge count changed (at most every
/// `rebuild_interval_s` while it grows), so drawing a frame does not scale with the roadmaps.
class SearchOverlay {
 public:
  explicit SearchOverlay(double rebuild_interval_s = 0.25) : interval_(rebuild_interval_s) {}
  /// `now_s`: a monotonic clock (the editor's frame time), for the rebuild throttle; pass a
  /// large increasing value (or 0 interval) to rebuild every time (scripts, golden images).
  void update(const Snapshot& s, const Selection& sel, double now_s);
  /// Appends the roadmaps shown, the selected node's ghost and the highlight to `scene`.
  void append(scene::Scene& scene, const Snapshot& s, const Selection& sel,
              scene::MeshCache& meshes) const;
  /// Component count of roadmap i as the overlay tracks it (0 before the first update).
  int components(std::size_t i) const;
  /// Increases whenever the geometry append() adds may have changed (a roadmap rebuilt or
  /// dropped): part of the editor's scene cache key.
  std::uint64_t version() const { return version_; }

 private:
  struct Cached {
    ComponentTracker tracker;
    scene::Scene part;  ///< the roadmap's lines and points
    int nodes = -1, edges = -1;
    scene::ColorBy by = scene::ColorBy::Component;
    double built_at = -1e30;
  };
  std::vector<Cached> cache_;
  std::uint64_t generation_ = ~0ull;
  std::uint64_t version_ = 0;
  double interval_;
};

}  // namespace asymov::ui
