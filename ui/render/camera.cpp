#include "render/camera.hpp"

#include <algorithm>
#include <cmath>

namespace asymov::ui {

namespace {
constexpr float kPi = 3.14159265358979f;
}

Eigen::Matrix4f look_at(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                        const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f s = f.cross(up);
  if (s.squaredNorm() < 1e-12f) s = f.cross(Eigen::Vector3f::UnitY());  // looking along up
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4f perspective(float fov_y_rad, float aspect, float near_z, float far_z) {
  const float f = 1.0f / std::tan(fov_y_rad / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_z + near_z) / (near_z - far_z);
  m(2, 3) = 2 * far_z * near_z / (near_z - far_z);
  m(3, 2) = -1;
  return m;
}

Eigen::Matrix4f orthographic(float left, float right, float bottom, float top, float near_z,
                             float far_z) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = 2 / (right - left);
  m(1, 1) = 2 / (top - bottom);
  m(2, 2) = -2 / (far_z - near_z);
  m(0, 3) = -(right + left) / (right - left);
  m(1, 3) = -(top + bottom) / (top - bottom);
  m(2, 3) = -(far_z + near_z) / (far_z - near_z);
  return m;
}

const char* camera_preset_names() {
  return "scenario, top, iso, front";
}

std::optional<View> camera_preset(const std::string& name, const scene::Scene& s) {
  if (name == "scenario" || name.empty()) return s.camera;
  Eigen::Vector3f lo(-5, -5, 0), hi(5, 5, 2);
  if (!s.bounds.empty()) lo = s.bounds.min, hi = s.bounds.max;
  const Eigen::Vector3f centre = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * (hi - lo).norm(), 0.5f);
  View v;
  v.fov_deg = s.camera.fov_deg > 1 ? s.camera.fov_deg : 45;
  // The bounding sphere just fitting the vertical field of view would leave worlds (flat, wide)
  // small in the frame: 0.8 of that distance keeps them whole in a 16:9 view.
  const float dist = 0.8f * radius / std::sin(v.fov_deg * kPi / 360.0f);
  Eigen::Vector3f dir;
  if (name == "top") {
    dir = Eigen::Vector3f(0, -0.0001f, 1);
    v.up = Eigen::Vector3f::UnitY();
  } else if (name == "iso") {
    dir = Eigen::Vector3f(1, -1, 1);
  } else if (name == "front") {
    dir = Eigen::Vector3f(0, -1, 0.35f);
  } else {
    return std::nullopt;
  }
  v.target = centre;
  v.eye = centre + dist * dir.normalized();
  if (name == "top") v.target.z() = 0;
  return v;
}

OrbitCamera::OrbitCamera(const View& v) : target_(v.target), fov_deg_(v.fov_deg) {
  const Eigen::Vector3f d = v.eye - v.target;
  distance_ = std::max(d.norm(), 1e-3f);
  yaw_ = std::atan2(d.y(), d.x());
  pitch_ = std::asin(std::clamp(d.z() / distance_, -1.0f, 1.0f));
}

void OrbitCamera::orbit(float dyaw, float dpitch) {
  yaw_ += dyaw;
  const float limit = 89.0f * kPi / 180.0f;
  pitch_ = std::clamp(pitch_ + dpitch, -limit, limit);
}

void OrbitCamera::pan(float dx, float dy) {
  const View v = view();
  const Eigen::Vector3f f = (v.target - v.eye).normalized();
  const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f u = s.cross(f);
  const float h = 2 * distance_ * std::tan(fov_deg_ * kPi / 360.0f);
  target_ += (-dx * s + dy * u) * h;
}

void OrbitCamera::zoom(float factor) {
  distance_ = std::clamp(distance_ * factor, 0.05f, 1e4f);
}

View OrbitCamera::view() const {
  View v;
  v.target = target_;
  v.eye =
      target_ + distance_ * Eigen::Vector3f(std::cos(pitch_) * std::cos(yaw_),
                                            std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_));
  v.up = Eigen::Vector3f::UnitZ();
  v.fov_deg = fov_deg_;
  return v;
}

}  // namespace asymov::ui
