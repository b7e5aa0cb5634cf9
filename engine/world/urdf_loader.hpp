// Robots from URDF through urdfdom 3.0.
//
// Mesh filenames are resolved as ROS users expect:
// * `package://NAME/REST`: for each root DIR, in order — the URDF's folder's parent, the
//   URDF's folder, each `search_path` entry, then each entry of the colon-separated
//   ASYMOV_PACKAGE_PATH and ROS_PACKAGE_PATH environment variables — DIR/NAME/REST is tried,
//   and DIR/REST too when DIR is itself named NAME (so PACKAGE/urdf/robot.urdf finds
//   PACKAGE/meshes/...). The first path that exists wins; packages are not searched for
//   recursively.
// * `file:///abs/path` is /abs/path; `file://rel` and a plain relative path are relative to
//   the URDF's folder; a plain absolute path is used as is. Other schemes are refused.
// A mesh must have one of the extensions mesh_loader.hpp reads; a missing one is reported
// with the URI, every path tried and the line of its <mesh>.
//
// urdfdom reports no line numbers, so the loader reads the file itself (at most 64 MiB),
// checks that it is well-formed XML (elements nested at most 256 deep) and checks the robot
// on that text before urdfdom sees it: numbers (finite, the right count), joint types and
// their parent / child links, limits (lower <= upper), non-zero axes, non-negative sizes,
// colours in [0, 1], mesh files, one tree with one root. Every problem found there is
// reported, each at the line and column of what it concerns. What urdfdom still rejects is
// reported at the link / joint / material its message names; urdfdom also drops some broken
// elements with only a log message, and any such message fails the load too.
//
// Joints: continuous becomes revolute with limits [-π, π]; floating and planar are refused
// (use the base type instead); <mimic> is ignored (the joint is an independent coordinate).
// Links are listed depth-first from the root, each link's children in joint-name order
// (urdfdom's), so a joint's parent link always precedes its child. Visual colours come from
// the material (also when defined at robot level by name); every <collision> and <visual> of
// a link is kept.
//
// urdfdom logs through console_bridge, which is global: urdf_loader.cpp silences it for the
// whole process on first use and captures messages during each parse under a mutex, so loads
// from several threads are safe (they parse one at a time).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "common/diagnostic.hpp"
#include "world/mesh_loader.hpp"
#include "world/world.hpp"

namespace asymov::world {

struct UrdfOptions {
  BaseType base = BaseType::Fixed;
  std::vector<std::string> search_path;  ///< extra package roots, before the environment's
};

/// Loads a whole robot (links in tree order from the root, joints topologically ordered) or
/// returns every error found, in file order (a single one for unreadable files, XML that is
/// not well-formed and what only urdfdom refuses). Continuous joints become revolute with
/// limits [-π, π]; floating and planar joints are refused (use the base type instead).
/// Robot::name is the <robot name>, Robot::base is opts.base; the rest keeps its defaults.
std::variant<Robot, std::vector<Diagnostic>> load_urdf(const std::string& path,
                                                       const UrdfOptions& opts, MeshCache& meshes);

}  // namespace asymov::world
