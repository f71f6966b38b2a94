#pragma once

// The three cameras of a rig, and one value per camera.
//
// halfdr's rig has a left, a center and a right camera (see rig.h for their frames).
// Everything that comes once per camera (views, masks, poses, device names) is a
// PerCamera<T>, indexed by CameraRole rather than by a number, so that `views[1]` for the
// center cannot be written and a loop over kCameraRoles names the camera it is at.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

#include "halfdr/common/enum_names.h"

namespace halfdr {

enum class CameraRole { kLeft = 0, kCenter = 1, kRight = 2 };
inline constexpr std::array<CameraRole, 3> kCameraRoles = {CameraRole::kLeft, CameraRole::kCenter,
                                                           CameraRole::kRight};
inline constexpr std::array<CameraRole, 2> kSideRoles = {CameraRole::kLeft, CameraRole::kRight};
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<CameraRole>, 3> kCameraRoleNames{{
    {CameraRole::kLeft, "left"},
    {CameraRole::kCenter, "center"},
    {CameraRole::kRight, "right"},
}};
// "left", "center", "right".
const char* ToString(CameraRole role);
// The role ToString names as `text`; none for any other text.
std::optional<CameraRole> ParseCameraRole(std::string_view text);
// The other side: left for right and right for left (center for center).
constexpr CameraRole Opposite(CameraRole role) {
  return role == CameraRole::kLeft ? CameraRole::kRight : role == CameraRole::kRight ? CameraRole::kLeft : role;
}

template <typename T>
class PerCamera {
 public:
  PerCamera() = default;
  PerCamera(T left, T center, T right) : values_{std::move(left), std::move(center), std::move(right)} {}
  // The same value for every camera.
  static PerCamera Filled(const T& value) { return PerCamera(value, value, value); }

  T& operator[](CameraRole role) { return values_[Index(role)]; }
  const T& operator[](CameraRole role) const { return values_[Index(role)]; }
  T& left() { return values_[0]; }
  T& center() { return values_[1]; }
  T& right() { return values_[2]; }
  const T& left() const { return values_[0]; }
  const T& center() const { return values_[1]; }
  const T& right() const { return values_[2]; }

  // The values in the order of kCameraRoles.
  auto begin() { return values_.begin(); }
  auto end() { return values_.end(); }
  auto begin() const { return values_.begin(); }
  auto end() const { return values_.end(); }

  bool operator==(const PerCamera&) const = default;

 private:
  static constexpr std::size_t Index(CameraRole role) { return static_cast<std::size_t>(role); }
  std::array<T, 3> values_{};
};

}  // namespace halfdr
