// Camera math (no GL): view and projection matrices, the named presets (the scenario's camera,
// top, iso, front) and the orbit / pan / zoom camera the editor drives with the mouse.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "scene/scene.hpp"

namespace asymov::ui {

using scene::View;

Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                        const Eigen::Vector3f& up);
/// OpenGL clip conventions (z in [-1, 1]).
Eigen::Matrix4f perspective(float fov_y_rad, float aspect, float near_z, float far_z);
Eigen::Matrix4f orthographic(float left, float right, float bottom, float top, float near_z,
                             float far_z);

/// "scenario" (the scene's own camera), "top", "iso", "front": fitted to the scene's bounds.
/// nullopt for an unknown name.
std::optional<View> camera_preset(const std::string& name, const scene::Scene& s);
/// The names camera_preset knows, for messages: "scenario, top, iso, front".
const char* camera_preset_names();

/// Orbit around a target: yaw about world z, pitch above the ground plane, distance.
class OrbitCamera {
 public:
  explicit OrbitCamera(const View& v = {});
  /// Radians; pitch is kept within (-89°, 89°).
  void orbit(float dyaw, float dpitch);
  /// Moves the target in the view plane by fractions of the view's height.
  void pan(float dx, float dy);
  /// Multiplies the distance by `factor` (> 1: away).
  void zoom(float factor);
  View view() const;

 private:
  Eigen::Vector3f target_;
  float distance_, yaw_, pitch_, fov_deg_;
};

}  // namespace asymov::ui
