#include "editor/search_panels.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace asymov::ui {
namespace {

// Status colours of the search tree (and their legend).
const ImVec4 kGoal{0.95f, 0.75f, 0.10f, 1};
const ImVec4 kOnPlan{0.30f, 0.80f, 0.35f, 1};
const ImVec4 kClosed{0.55f, 0.55f, 0.58f, 1};
const ImVec4 kPending{0.95f, 0.55f, 0.20f, 1};
const ImVec4 kFront{0.45f, 0.70f, 1.00f, 1};
const ImVec4 kAdded{0.40f, 0.85f, 0.45f, 1};
const ImVec4 kRemoved{0.95f, 0.40f, 0.40f, 1};
const ImVec4 kDim{0.65f, 0.65f, 0.68f, 1};

enum class TreeStatus { Front, Pending, Closed, Goal, OnPlan };

TreeStatus status_of(const hybrid::StateInfo& i, bool on_plan) {
  if (i.goal) return TreeStatus::Goal;
  if (on_plan) return TreeStatus::OnPlan;
  if (i.closed) return TreeStatus::Closed;
  if (i.pending > 0) return TreeStatus::Pending;
  return TreeStatus::Front;
}
const ImVec4& color_of(TreeStatus s) {
  switch (s) {
    case TreeStatus::Goal:
      return kGoal;
    case TreeStatus::OnPlan:
      return kOnPlan;
    case TreeStatus::Closed:
      return kClosed;
    case TreeStatus::Pending:
      return kPending;
    case TreeStatus::Front:
      break;
  }
  return kFront;
}

bool contains_ci(const std::string& hay, const char* needle) {
  if (!needle || !*needle) return true;
  const std::string n(needle);
  return std::search(hay.begin(), hay.end(), n.begin(), n.end(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(a)) ==
                  std::tolower(static_cast<unsigned char>(b));
         }) != hay.end();
}

/// The tree in depth-first order (children in id order), rebuilt when the snapshot's state
/// list changed; with the states on the final plan marked.
struct TreeOrder {
  std::uint64_t generation = ~0ull, seq = 0;
  std::vector<int> order;
  std::vector<char> on_plan;
  std::string filter;
  std::vector<int> shown;  ///< order filtered
};

void rebuild(TreeOrder& t, const Snapshot& s, const char* filter) {
  const std::size_t n = s.states.size();
  std::vector<std::vector<int>> children(n);
  std::vector<int> roots;
  for (std::size_t i = 0; i < n; ++i) {
    const int p = s.states[i].parent;
    if (p >= 0 && static_cast<std::size_t>(p) < n)
      children[static_cast<std::size_t>(p)].push_back(static_cast<int>(i));
    else
      roots.push_back(static_cast<int>(i));
  }
  t.order.clear();
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    t.order.push_back(v);
    const auto& c = children[static_cast<std::size_t>(v)];
    for (auto it = c.rbegin(); it != c.rend(); ++it) stack.push_back(*it);
  }
  t.on_plan.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (s.states[i].goal)
      for (int v = static_cast<int>(i); v >= 0 && static_cast<std::size_t>(v) < n;
           v = s.states[static_cast<std::size_t>(v)].parent) {
        if (t.on_plan[static_cast<std::size_t>(v)]) break;
        t.on_plan[static_cast<std::size_t>(v)] = 1;
      }
  t.filter = filter;
  t.shown.clear();
  for (int v : t.order) {
    const hybrid::StateInfo& i = s.states[static_cast<std::size_t>(v)];
    if (t.filter.empty() || contains_ci(i.action, filter) ||
        contains_ci(std::to_string(i.id), filter[0] == '#' ? filter + 1 : filter))
      t.shown.push_back(v);
  }
  t.generation = s.generation;
  t.seq = s.seq;
}

/// A filled disc of colour `c` at the cursor, one text line high, then the cursor after it.
void dot(const ImVec4& c) {
  const float h = ImGui::GetTextLineHeight();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::GetWindowDrawList()->AddCircleFilled(ImVec2(p.x + h * 0.4f, p.y + h * 0.5f), h * 0.3f,
                                              ImGui::GetColorU32(c));
  ImGui::Dummy(ImVec2(h * 0.8f, h));
  ImGui::SameLine(0, 2);
}

void legend_item(const ImVec4& c, const char* label) {
  dot(c);
  ImGui::TextUnformatted(label);
  ImGui::SameLine();
}

void select_state(Selection& sel, PanelOutput& out, int id) {
  sel.state = id;
  out.commands.emplace_back(std::in_place_type<cmd::Select>, id);
}

}  // namespace

// ------------------------------------------------------------------ search tree

void search_tree_panel(const Snapshot& s, Selection& sel, PanelOutput& out) {
  static TreeOrder tree;
  static char filter[128] = "";
  const std::size_t n = s.states.size();
  int front = 0, closed = 0, pending = 0, goals = 0;
  for (const auto& chunk : s.states.chunks())
    for (const hybrid::StateInfo& i : *chunk) {
      goals += i.goal;
      closed += i.closed && !i.goal;
      pending += i.pending > 0 && !i.closed && !i.goal;
      front += !i.closed && !i.goal;
    }
  ImGui::Text("%zu states  front %d  pending %d  closed %d  goal %d", n, front, pending, closed,
              goals);
  legend_item(kFront, "front");
  legend_item(kPending, "pending");
  legend_item(kClosed, "closed");
  legend_item(kOnPlan, "plan");
  legend_item(kGoal, "goal");
  ImGui::NewLine();
  ImGui::SetNextItemWidth(-80);
  ImGui::InputTextWithHint("##treefilter", "filter: action or #id", filter, sizeof filter);
  ImGui::SameLine();
  ImGui::Checkbox("follow", &sel.follow_newest);
  if (tree.generation != s.generation || tree.seq != s.seq || tree.filter != filter)
    rebuild(tree, s, filter);
  // Following the search: the newest state while it runs.
  if (sel.follow_newest && s.phase == Phase::Running && n > 0 &&
      sel.state != static_cast<int>(n) - 1)
    select_state(sel, out, static_cast<int>(n) - 1);
  if (sel.state >= 0 && static_cast<std::size_t>(sel.state) >= n && s.generation != 0)
    sel.state = -1;

  ImGui::BeginChild("##tree", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
  ImGuiListClipper clip;
  clip.Begin(static_cast<int>(tree.shown.size()));
  const float indent = 12.0f * ImGui::GetFontSize() / 13.0f;
  while (clip.Step())
    for (int row = clip.DisplayStart; row < clip.DisplayEnd; ++row) {
      const int id = tree.shown[static_cast<std::size_t>(row)];
      const hybrid::StateInfo& i = s.states[static_cast<std::size_t>(id)];
      const TreeStatus st = status_of(i, tree.on_plan[static_cast<std::size_t>(id)] != 0);
      // The whole row is the selectable; its contents are drawn over it.
      ImGui::PushID(id);
      const float x = ImGui::GetCursorPosX();
      if (ImGui::Selectable("##row", sel.state == id, ImGuiSelectableFlags_AllowItemOverlap)) {
        sel.follow_newest = false;
        select_state(sel, out, id);
      }
      ImGui::SameLine(x + indent * static_cast<float>(std::min(i.depth, 40)), 0);
      dot(color_of(st));
      ImGui::TextColored(color_of(st), "#%d", i.id);
      ImGui::SameLine();
      ImGui::TextUnformatted(i.action.empty() ? "(initial state)" : i.action.c_str());
      ImGui::SameLine();
      char extra[64] = "";
      if (i.pending > 0) std::snprintf(extra, sizeof extra, "  pending %d", i.pending);
      ImGui::TextColored(kDim, "h %.3g  g %.3g%s%s", i.h, i.g, extra,
                         i.revision > 0 ? "  re-instantiated" : "");
      ImGui::PopID();
    }
  clip.End();
  ImGui::EndChild();
}

// ------------------------------------------------------------------ inspector

namespace {

void fact_list(const char* title, const std::vector<std::string>& facts, const ImVec4* color,
               const char* prefix, const char* filter) {
  if (facts.empty()) return;
  char head[96];
  std::snprintf(head, sizeof head, "%s (%zu)", title, facts.size());
  if (!ImGui::TreeNodeEx(head, color ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
  for (const std::string& f : facts) {
    if (!contains_ci(f, filter)) continue;
    if (color)
      ImGui::TextColored(*color, "%s%s", prefix, f.c_str());
    else
      ImGui::TextUnformatted(f.c_str());
  }
  ImGui::TreePop();
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

}  // namespace

void inspector_panel(const Snapshot& s, Selection& sel, PanelOutput& out) {
  static char filter[128] = "";
  if (!s.detail || s.detail->info.id != sel.state) {
    ImGui::TextDisabled(sel.state >= 0 ? "Loading state #%d..."
                                       : "Select a state in the search tree to inspect it.",
                        sel.state);
    return;
  }
  const hybrid::StateDetail& d = *s.detail;
  const hybrid::StateInfo& i = d.info;
  const char* status = i.goal ? "goal" : i.closed ? "closed" : i.pending ? "pending" : "front";
  ImGui::Text("State #%d  depth %d  %s", i.id, i.depth, status);
  ImGui::Text("h %.4g   g %.4g   parent #%d", i.h, i.g, i.parent);
  ImGui::TextWrapped("reached by %s", i.action.empty() ? "(initial state)" : i.action.c_str());
  if (i.revision > 0)
    ImGui::TextColored(kPending, "earlier positions were re-instantiated to reach it");
  if (i.parent >= 0) {
    if (ImGui::SmallButton("go to parent")) select_state(sel, out, i.parent);
    ImGui::SameLine();
  }
  if (ImGui::SmallButton("frame in view")) out.frame_selection = true;
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##factfilter", "filter facts", filter, sizeof filter);

  // A replayed trace tells the tree, h, g and the pending actions, not the facts or geometry.
  const bool recorded = !d.facts.empty() || !d.robots.empty();
  if (!recorded) {
    ImGui::TextDisabled("facts and geometric positions: not in a trace (replayed search)");
  } else if (ImGui::CollapsingHeader("Symbolic state", ImGuiTreeNodeFlags_DefaultOpen)) {
    fact_list("added", d.added, &kAdded, "+ ", filter);
    fact_list("removed", d.removed, &kRemoved, "- ", filter);
    fact_list("on facts", d.on_facts, &kFront, "", filter);
    fact_list("all facts", d.facts, nullptr, "", filter);
  }
  if (recorded && ImGui::CollapsingHeader("Geometric positions", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::BeginTable("##robots", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
      ImGui::TableSetupColumn("robot");
      ImGui::TableSetupColumn("as");
      ImGui::TableSetupColumn("roadmap");
      ImGui::TableSetupColumn("node");
      ImGui::TableHeadersRow();
      for (const hybrid::RobotPosition& r : d.robots) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(r.robot.c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(r.carrying.empty() ? "alone" : r.carrying.c_str());
        ImGui::TableNextColumn();
        const bool ok = r.roadmap >= 0 && static_cast<std::size_t>(r.roadmap) < s.roadmaps.size();
        ImGui::TextUnformatted(ok ? s.roadmaps[static_cast<std::size_t>(r.roadmap)].name.c_str()
                                  : "-");
        ImGui::TableNextColumn();
        ImGui::PushID(r.robot.c_str());
        char node[24];
        std::snprintf(node, sizeof node, "%d", r.node);
        if (ImGui::SmallButton(node) && ok) {
          sel.roadmap = r.roadmap;
          sel.node = r.node;
        }
        ImGui::PopID();
      }
      ImGui::EndTable();
    }
    if (ImGui::BeginTable("##objects", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
      ImGui::TableSetupColumn("object");
      ImGui::TableSetupColumn("where");
      ImGui::TableSetupColumn("x, y, z");
      ImGui::TableHeadersRow();
      for (const hybrid::ObjectPosition& o : d.objects) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(o.object.c_str());
        ImGui::TableNextColumn();
        if (o.absent)
          ImGui::TextDisabled("absent");
        else if (!o.carrier.empty())
          ImGui::Text("carried by %s", o.carrier.c_str());
        else
          ImGui::Text("on %s", o.support.empty() ? "?" : o.support.c_str());
        ImGui::TableNextColumn();
        const auto& t = o.pose.translation();
        ImGui::Text("%.2f, %.2f, %.2f", t.x(), t.y(), t.z());
      }
      ImGui::EndTable();
    }
  }
  std::vector<std::string> hovered;
  if (recorded && ImGui::CollapsingHeader("Motions: accessibility and constraints",
                                          ImGuiTreeNodeFlags_DefaultOpen)) {
    if (d.motions.empty()) ImGui::TextDisabled("no robot has moved on the way here");
    for (const hybrid::MotionInfo& m : d.motions) {
      ImGui::PushID(m.robot.c_str());
      const bool ok = m.roadmap >= 0 && static_cast<std::size_t>(m.roadmap) < s.roadmaps.size();
      if (ImGui::TreeNodeEx("##m", ImGuiTreeNodeFlags_DefaultOpen, "%s: %s", m.robot.c_str(),
                            m.action.c_str())) {
        ImGui::Text("roadmap %s",
                    ok ? s.roadmaps[static_cast<std::size_t>(m.roadmap)].name.c_str() : "-");
        ImGui::Text("node %d -> %d, path of %d nodes", m.from, m.target, m.path_nodes);
        ImGui::SameLine();
        if (ImGui::SmallButton("show target") && ok) {
          sel.roadmap = m.roadmap;
          sel.node = m.target;
        }
        std::string acc;
        for (std::size_t k = 0; k < m.accessibility.size() && k < 24; ++k) {
          if (k) acc += ' ';
          acc += std::to_string(m.accessibility[k]);
        }
        if (m.accessibility.size() > 24) acc += " ...";
        ImGui::TextWrapped("accessibility list (%zu): %s", m.accessibility.size(), acc.c_str());
        const std::string cons = join(m.constraints);
        ImGui::TextWrapped("constraint list (%zu): %s", m.constraints.size(), cons.c_str());
        if (ImGui::IsItemHovered()) {
          hovered = m.constraints;
          ImGui::SetTooltip("highlighted in the viewport");
        }
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("Pending actions", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (d.pending.empty()) ImGui::TextDisabled("none");
    for (const hybrid::PendingInfo& p : d.pending) {
      ImGui::TextColored(kPending, "%s", p.action.c_str());
      ImGui::Indent();
      ImGui::TextWrapped("not applicable now: %s", p.why.c_str());
      if (!p.waits_on.empty())
        ImGui::TextWrapped("reconsidered when these roadmaps grow: %s", join(p.waits_on).c_str());
      if (p.retries > 0) ImGui::Text("found blocked again %d times", p.retries);
      ImGui::Unindent();
    }
  }
  if (!d.tried.empty() && ImGui::CollapsingHeader("Actions already tried from it"))
    for (const std::string& t : d.tried) ImGui::TextUnformatted(t.c_str());
  sel.highlight = std::move(hovered);
}

// ------------------------------------------------------------------ roadmaps

void roadmap_panel(const Snapshot& s, Selection& sel, PanelOutput& out) {
  (void)out;
  if (sel.roadmap_visible.size() < s.roadmaps.size())
    sel.roadmap_visible.resize(s.roadmaps.size(), 1);
  ImGui::Checkbox("show roadmaps", &sel.roadmaps_shown);
  ImGui::TextUnformatted("colour:");
  ImGui::SameLine();
  int by = sel.color_by == scene::ColorBy::Component ? 1 : 0;
  ImGui::RadioButton("road type", &by, 0);
  ImGui::SameLine();
  ImGui::RadioButton("component", &by, 1);
  sel.color_by = by ? scene::ColorBy::Component : scene::ColorBy::RoadType;
  if (s.roadmaps.empty()) {
    ImGui::TextDisabled("no roadmaps yet");
    return;
  }
  // One entry a roadmap (the left column is narrow): visibility and name, then its figures.
  for (std::size_t i = 0; i < s.roadmaps.size(); ++i) {
    const RoadmapView& r = s.roadmaps[i];
    ImGui::PushID(static_cast<int>(i));
    bool vis = sel.roadmap_visible[i] != 0;
    if (ImGui::Checkbox("##v", &vis)) sel.roadmap_visible[i] = vis ? 1 : 0;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("show this roadmap in the viewport");
    ImGui::SameLine();
    if (ImGui::Selectable(r.name.c_str(), sel.roadmap == static_cast<int>(i))) {
      sel.roadmap = static_cast<int>(i);
      sel.node = std::clamp(sel.node, 0, std::max(0, r.node_count() - 1));
    }
    ImGui::Indent(ImGui::GetFrameHeight() + ImGui::GetStyle().ItemSpacing.x);
    ImGui::TextColored(kDim, "%d nodes  %zu edges  %d comp.", r.node_count(), r.edges.size(),
                       r.components);
    ImGui::Unindent(ImGui::GetFrameHeight() + ImGui::GetStyle().ItemSpacing.x);
    ImGui::PopID();
  }
  if (sel.roadmap >= 0 && static_cast<std::size_t>(sel.roadmap) < s.roadmaps.size()) {
    const RoadmapView& r = s.roadmaps[static_cast<std::size_t>(sel.roadmap)];
    ImGui::Separator();
    ImGui::Text("%s", r.name.c_str());
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
    ImGui::InputInt("node", &sel.node);
    sel.node = std::clamp(sel.node, -1, r.node_count() - 1);
    if (sel.node >= 0) {
      const world::Config q = r.node(sel.node);
      std::string txt;
      char b[32];
      for (double x : q) {
        std::snprintf(b, sizeof b, "%s%.3f", txt.empty() ? "" : ", ", x);
        txt += b;
      }
      ImGui::TextWrapped("q = (%s)", txt.c_str());
      ImGui::TextDisabled("shown as a ghost in the viewport");
    }
    if (ImGui::SmallButton("clear node")) sel.node = -1;
  }
}

// ------------------------------------------------------------------ plots

namespace {

/// Up to `width` points of one series (the maximum of each bucket), from the snapshot's series.
template <class F>
std::vector<float> downsample(const Chunked<StepSample, 1024>& ser, std::size_t width, F&& f) {
  const std::size_t n = ser.size();
  std::vector<float> out;
  if (n == 0) return out;
  const std::size_t buckets = std::min(n, std::max<std::size_t>(width, 1));
  out.assign(buckets, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t b = i * buckets / n;
    out[b] = std::max(out[b], f(ser[i]));
  }
  return out;
}

struct PlotCache {
  std::uint64_t generation = ~0ull;
  std::size_t size = ~std::size_t{0};
  std::vector<float> front, nodes, comps, ms;
};

void plot(const char* label, const std::vector<float>& v, const char* unit) {
  char overlay[64];
  std::snprintf(overlay, sizeof overlay, "%s: %.4g%s", label, v.empty() ? 0.0f : v.back(), unit);
  float hi = 0;
  for (float x : v) hi = std::max(hi, x);
  // An explicit size: 1.86's PlotLines takes no negative ("fill") width.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImGui::PlotLines(
      ("##" + std::string(label)).c_str(), v.data(), static_cast<int>(v.size()), 0, overlay, 0.0f,
      hi > 0 ? hi * 1.05f : 1.0f,
      ImVec2(std::max(avail.x, 40.0f), std::max(ImGui::GetFontSize() * 2.5f,
                                                (avail.y - ImGui::GetStyle().ItemSpacing.y) / 2)));
}

}  // namespace

void plots_panel(const Snapshot& s) {
  static PlotCache c;
  if (c.generation != s.generation || c.size != s.series.size()) {
    const std::size_t w = 600;
    c.front = downsample(s.series, w, [](const StepSample& x) { return float(x.front); });
    c.nodes = downsample(s.series, w, [](const StepSample& x) { return float(x.nodes); });
    c.comps = downsample(s.series, w, [](const StepSample& x) { return float(x.components); });
    c.ms = downsample(s.series, w, [](const StepSample& x) { return x.step_ms; });
    c.generation = s.generation;
    c.size = s.series.size();
  }
  if (s.series.empty()) {
    ImGui::TextDisabled("plots appear once the search steps");
    return;
  }
  ImGui::Text("over %zu steps (each point: the largest value of its bucket)", s.series.size());
  // Two by two: front and nodes, components and time per step.
  if (ImGui::BeginTable("##plots", 2, ImGuiTableFlags_SizingStretchSame,
                        ImGui::GetContentRegionAvail())) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    plot("front size", c.front, "");
    plot("components", c.comps, "");
    ImGui::TableNextColumn();
    plot("roadmap nodes", c.nodes, "");
    plot("time per step", c.ms, " ms");
    ImGui::EndTable();
  }
}

// ------------------------------------------------------------------ log

void log_panel(const Snapshot& s) {
  static char filter[128] = "";
  static std::vector<int> shown;
  static std::uint64_t gen = ~0ull;
  static std::size_t seen = 0;
  static std::string last_filter;
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##logfilter", "filter events (action, body, event name)", filter,
                           sizeof filter);
  if (gen != s.generation || last_filter != filter || seen > s.log.size()) {
    shown.clear();
    seen = 0;
    gen = s.generation;
    last_filter = filter;
  }
  for (; seen < s.log.size(); ++seen) {
    const LogLine& l = s.log[seen];
    if (contains_ci(l.json, filter)) shown.push_back(static_cast<int>(seen));
  }
  ImGui::BeginChild("##log", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
  const bool at_bottom = ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 2;
  ImGuiListClipper clip;
  clip.Begin(static_cast<int>(shown.size()));
  while (clip.Step())
    for (int row = clip.DisplayStart; row < clip.DisplayEnd; ++row) {
      const LogLine& l = s.log[static_cast<std::size_t>(shown[static_cast<std::size_t>(row)])];
      const std::string text = log_text(l);
      ImGui::TextColored(kDim, "%5d", l.step);
      ImGui::SameLine();
      const bool warn = l.event == "validation-failed" || l.event == "pending" ||
                        l.event == "reinstantiation-failed" || l.event == "error";
      const bool good = l.event == "goal-reached" || l.event == "reinstantiated";
      if (warn)
        ImGui::TextColored(kPending, "%s", text.c_str());
      else if (good)
        ImGui::TextColored(kOnPlan, "%s", text.c_str());
      else
        ImGui::TextUnformatted(text.c_str());
    }
  clip.End();
  if (at_bottom) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
}

// ------------------------------------------------------------------ overlay

void SearchOverlay::update(const Snapshot& s, const Selection& sel, double now_s) {
  if (generation_ != s.generation) {
    cache_.clear();
    generation_ = s.generation;
    ++version_;
  }
  cache_.resize(s.roadmaps.size());
  if (!s.problem) return;
  const world::World& w = s.problem->scenario.world;
  for (std::size_t i = 0; i < s.roadmaps.size(); ++i) {
    const RoadmapView& r = s.roadmaps[i];
    Cached& c = cache_[i];
    c.tracker.update(r);
    const bool shown =
        sel.roadmaps_shown && (i >= sel.roadmap_visible.size() || sel.roadmap_visible[i] != 0);
    if (!shown) continue;
    const bool grew = c.nodes != r.node_count() || c.edges != static_cast<int>(r.edges.size());
    const bool recolour = c.by != sel.color_by;
    if (!grew && !recolour) continue;
    if (grew && !recolour && c.nodes >= 0 && now_s - c.built_at < interval_) continue;
    scene::RoadmapGraph g;
    g.robot = r.robot;
    g.road_type = r.road_type;
    const int n = r.node_count();
    g.nodes.reserve(static_cast<std::size_t>(n));
    g.component.reserve(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      g.nodes.push_back(r.node(k));
      g.component.push_back(c.tracker.component(k));
    }
    g.edges.reserve(r.edges.size());
    for (const auto& chunk : r.edges.chunks())
      g.edges.insert(g.edges.end(), chunk->begin(), chunk->end());
    g.edges.resize(r.edges.size());
    c.part = scene::Scene{};
    scene::add_roadmap(c.part, w, g, sel.color_by);
    c.nodes = n;
    c.edges = static_cast<int>(r.edges.size());
    c.by = sel.color_by;
    c.built_at = now_s;
    ++version_;
  }
}

int SearchOverlay::components(std::size_t i) const {
  return i < cache_.size() ? cache_[i].tracker.count() : 0;
}

void SearchOverlay::append(scene::Scene& scene, const Snapshot& s, const Selection& sel,
                           scene::MeshCache& meshes) const {
  if (!s.problem) return;
  const world::World& w = s.problem->scenario.world;
  if (sel.roadmaps_shown)
    for (std::size_t i = 0; i < cache_.size() && i < s.roadmaps.size(); ++i) {
      if (i < sel.roadmap_visible.size() && !sel.roadmap_visible[i]) continue;
      const scene::Scene& p = cache_[i].part;
      scene.lines.insert(scene.lines.end(), p.lines.begin(), p.lines.end());
      scene.points.insert(scene.points.end(), p.points.begin(), p.points.end());
    }
  if (sel.roadmap >= 0 && static_cast<std::size_t>(sel.roadmap) < s.roadmaps.size() &&
      sel.node >= 0) {
    const RoadmapView& r = s.roadmaps[static_cast<std::size_t>(sel.roadmap)];
    if (sel.node < r.node_count() && r.robot >= 0 &&
        static_cast<std::size_t>(r.robot) < w.robots.size()) {
      const scene::Color ghost{0.95f, 0.55f, 0.15f, 0.45f};
      scene::add_robot(scene, w, r.robot, r.node(sel.node), meshes, scene::kGhost, &ghost);
    }
  }
  std::vector<std::string> names = sel.highlight;
  if (!sel.body.empty()) names.push_back(sel.body);
  for (const std::string& n : names) {
    if (const int r = w.robot_index(n); r >= 0)
      scene::highlight(scene, {scene::BodyRef::Kind::Link, r, -1});
    else if (const int o = w.object_index(n); o >= 0)
      scene::highlight(scene, {scene::BodyRef::Kind::Object, o, -1});
    else if (const int st = w.static_index(n); st >= 0)
      scene::highlight(scene, {scene::BodyRef::Kind::Static, st, -1});
  }
}

}  // namespace asymov::ui
