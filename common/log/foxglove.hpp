#pragma once
// Fixed-capacity C++ mirrors of the Foxglove schemas in idl/foxglove.idl (field names and
// order identical; meaning, units and frames documented there), for recording at 1 kHz
// through the Recorder like every other signal. Capacities are what this project sends:
// frame names up to 15 characters, up to 4 transforms per FrameTransforms, one entity per
// SceneUpdate with at most one arrow, cube, sphere and cylinder. Builders from poses and wrenches
// are in services/common/foxglove_scene.hpp.

#include <cstdint>

#include "log/bounded.hpp"

namespace teleop::log::foxglove {

using FrameId = BoundedString<15>;

struct Time {
  std::uint32_t sec = 0;
  std::uint32_t nsec = 0;
};
struct Duration {
  std::int32_t sec = 0;
  std::uint32_t nsec = 0;
};
struct Vector3 {
  double x = 0, y = 0, z = 0;
};
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};
struct Pose {
  Vector3 position;
  Quaternion orientation;
};
struct Color {
  double r = 1, g = 1, b = 1, a = 1;
};

struct FrameTransform {
  Time timestamp;
  FrameId parent_frame_id;
  FrameId child_frame_id;
  Vector3 translation;
  Quaternion rotation;
};
struct FrameTransforms {
  BoundedSequence<FrameTransform, 4> transforms;
};

struct PoseInFrame {
  Time timestamp;
  FrameId frame_id;
  Pose pose;
};

struct ArrowPrimitive {
  Pose pose;
  double shaft_length = 0, shaft_diameter = 0, head_length = 0, head_diameter = 0;
  Color color;
};
struct CubePrimitive {
  Pose pose;
  Vector3 size;
  Color color;
};
struct SpherePrimitive {
  Pose pose;
  Vector3 size;
  Color color;
};
struct CylinderPrimitive {
  Pose pose;
  Vector3 size;
  double bottom_scale = 1, top_scale = 1;
  Color color;
};

struct SceneEntity {
  Time timestamp;
  FrameId frame_id;
  BoundedString<15> id;
  Duration lifetime;
  bool frame_locked = false;
  EmptySequence metadata;
  BoundedSequence<ArrowPrimitive, 1> arrows;
  BoundedSequence<CubePrimitive, 1> cubes;
  BoundedSequence<SpherePrimitive, 1> spheres;
  BoundedSequence<CylinderPrimitive, 1> cylinders;
  EmptySequence lines, triangles, texts, models;
};
struct SceneUpdate {
  EmptySequence deletions;
  BoundedSequence<SceneEntity, 1> entities;
};

}  // namespace teleop::log::foxglove
