// Composed robots (seed §2.2): a robot plus objects rigidly attached to its links — a forklift
// carrying a box — and, recursively, objects attached to attached objects ("a table can be
// composed of a board and a leg"). The composition's collision geometry is the robot's links
// plus every attached object at `parent pose * transform`.
#pragma once

#include <string>
#include <vector>

#include "world/kinematics.hpp"
#include "world/world.hpp"

namespace asymov::world {

struct Attachment {
  int object = -1;
  int link = -1;                      ///< robot link it hangs on (when parent_attachment < 0)
  int parent_attachment = -1;         ///< index of an earlier attachment it hangs on, or -1
  Pose transform = Pose::Identity();  ///< object frame in the parent's frame
};

struct Composition {
  int robot = -1;
  std::vector<Attachment> attachments;  ///< parents precede children

  /// Attaches `object` to robot link `link` at grasp `g` (parameter t).
  Composition& grasp(const World& w, int grasp_index, double t = 0);
  /// Attaches `object` to the earlier attachment `parent` at `transform`.
  Composition& stack(int object, int parent, const Pose& transform);

  bool carries(int object) const;
  /// Empty when well formed (indices valid, no object twice, parents first).
  std::string check(const World& w) const;
};

/// World poses of the attached objects, in attachment order, given the link poses.
void attachment_poses(const Composition& c, const std::vector<Pose>& link_poses,
                      std::vector<Pose>& out);

/// Per-link extra radius the attached objects add (for swept_bound).
std::vector<double> attachment_reach(const World& w, const Composition& c);

/// World-frame bounds of the composition's collision shapes (links and attached objects) at q.
Eigen::AlignedBox3d composition_bounds(const World& w, const Composition& c, const Config& q);

}  // namespace asymov::world
