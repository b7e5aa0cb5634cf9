#include "world/composition.hpp"

#include <algorithm>

#include "world/pose_product.hpp"

namespace asymov::world {

namespace {
double object_radius(const Object& o) {
  Link l;
  l.collision = o.collision;
  return link_radius(l);
}
}  // namespace

Composition& Composition::grasp(const World& w, int gi, double t) {
  const Grasp& g = w.grasps.at(gi);
  robot = g.robot;
  attachments.push_back({g.object, g.link, -1, g.at(t)});
  return *this;
}

Composition& Composition::stack(int object, int parent, const Pose& transform) {
  attachments.push_back({object, -1, parent, transform});
  return *this;
}

bool Composition::carries(int object) const {
  return std::any_of(attachments.begin(), attachments.end(),
                     [&](const Attachment& a) { return a.object == object; });
}

std::string Composition::check(const World& w) const {
  if (robot < 0 || robot >= static_cast<int>(w.robots.size())) return "no such robot";
  const Robot& r = w.robots[robot];
  for (std::size_t i = 0; i < attachments.size(); ++i) {
    const Attachment& a = attachments[i];
    if (a.object < 0 || a.object >= static_cast<int>(w.objects.size()))
      return "attachment " + std::to_string(i) + " names no object";
    for (std::size_t k = 0; k < i; ++k)
      if (attachments[k].object == a.object)
        return "object '" + w.objects[a.object].name + "' is attached twice";
    if (a.parent_attachment >= 0) {
      if (a.parent_attachment >= static_cast<int>(i))
        return "attachment " + std::to_string(i) + " hangs on a later attachment";
    } else if (a.link < 0 || a.link >= static_cast<int>(r.links.size())) {
      return "attachment " + std::to_string(i) + " names no link of robot '" + r.name + "'";
    }
  }
  return {};
}

void attachment_poses(const Composition& c, const std::vector<Pose>& link_poses,
                      std::vector<Pose>& out) {
  out.resize(c.attachments.size());
  for (std::size_t i = 0; i < c.attachments.size(); ++i) {
    const Attachment& a = c.attachments[i];
    const Pose& parent = a.parent_attachment >= 0 ? out[a.parent_attachment] : link_poses[a.link];
    out[i] = pose_product(parent, a.transform);
  }
}

std::vector<double> attachment_reach(const World& w, const Composition& c) {
  const Robot& r = w.robots.at(c.robot);
  std::vector<double> extra(r.links.size(), 0.0);
  // reach of each attachment from its own frame, then accumulated into its root link
  std::vector<double> reach(c.attachments.size(), 0.0);
  for (std::size_t i = c.attachments.size(); i-- > 0;) {
    const Attachment& a = c.attachments[i];
    reach[i] = std::max(reach[i], object_radius(w.objects[a.object]));
    const double from_parent = a.transform.translation().norm() + reach[i];
    if (a.parent_attachment >= 0)
      reach[a.parent_attachment] = std::max(reach[a.parent_attachment], from_parent);
    else
      extra[a.link] = std::max(extra[a.link], from_parent);
  }
  return extra;
}

Eigen::AlignedBox3d composition_bounds(const World& w, const Composition& c, const Config& q) {
  const Robot& r = w.robots.at(c.robot);
  thread_local std::vector<Pose> links, att;  // scratch: called per motion sample
  forward_kinematics(r, q, links);
  attachment_poses(c, links, att);
  Eigen::AlignedBox3d box;
  for (std::size_t l = 0; l < links.size(); ++l) add_bounds(r.links[l].collision, links[l], box);
  for (std::size_t i = 0; i < c.attachments.size(); ++i)
    add_bounds(w.objects.at(c.attachments[i].object).collision, att[i], box);
  return box;
}

}  // namespace asymov::world
