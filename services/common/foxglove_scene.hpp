#pragma once
// Builders of the Foxglove-native samples a service records for the 3D panel (schemas in
// idl/foxglove.idl, C++ mirrors in log/foxglove.hpp). Pure and allocation-free, so the
// 1 kHz thread may call them (at the rates in docs/live.md: transforms 50 Hz, scene 10 Hz).
// Frame names used in this project: "W" world, "S" vehicle body, "Sref" reference, "M"
// handle idle pose, "H" handle, "tip" the tool tip (S translated by r_ST_S).

#include <cstdint>
#include <string_view>

#include "devices/world_shape.hpp"
#include "log/foxglove.hpp"
#include "math/lie.hpp"

namespace teleop::service::scene {

namespace fg = log::foxglove;

// Steady-clock ns -> Foxglove Time (seconds + nanoseconds).
fg::Time time_of(std::int64_t t_ns);

// X_parent_child: the child's origin in parent and the rotation child -> parent.
fg::FrameTransform frame_transform(std::int64_t t_ns, std::string_view parent,
                                   std::string_view child, const math::SE3& X_parent_child);
// Appends one transform; false (nothing added) if the message is full (4).
bool add_transform(fg::FrameTransforms& out, const fg::FrameTransform& transform);
fg::PoseInFrame pose_in_frame(std::int64_t t_ns, std::string_view frame, const math::SE3& X_frame_body);

// One shape of the structure as entity `id` (e.g. "structure3", at most 15 characters) in W,
// in the shape's colour: a plane as a 2 cm thick cube behind its surface (2 m x 2 m where it
// is unbounded), a box as a cube, a cylinder as a cylinder, a capsule as a cylinder of its
// full length (caps included), a sphere or ellipsoid as a sphere [m].
fg::SceneUpdate structure_shape(std::int64_t t_ns, std::string_view id, const devices::WorldShape& shape);
// The analytic world's wall: the unbounded plane through point_W with outward normal normal_W
// (as sim::WallParams) [m], as structure_shape draws it, entity "wall".
fg::SceneUpdate wall(std::int64_t t_ns, const math::Vec3& normal_W, const math::Vec3& point_W);
// The tool rod: a 2 cm cylinder in S from the CoM to the tip r_ST_S [m].
fg::SceneUpdate tool_rod(std::int64_t t_ns, const math::Vec3& r_ST_S);
// The contact force as an arrow in S starting at the tip r_ST_S [m]: direction of f_S [N],
// shaft length |f_S| * m_per_N [m]. A zero force gives a zero-length (invisible) arrow.
fg::SceneUpdate wrench_arrow(std::int64_t t_ns, const math::Vec3& r_ST_S, const math::Vec3& f_S,
                             double m_per_N = 0.05);

// A rotor arm's thrust as an arrow in S from the arm's tilt axis p_S [m] along f_S [N], shaft
// |f_S| * m_per_N [m]; `id` names the entity (e.g. "rotor3", at most 15 characters). The
// arrow's tilt is the arm's.
fg::SceneUpdate thrust_arrow(std::int64_t t_ns, std::string_view id, const math::Vec3& p_S, const math::Vec3& f_S,
                             double m_per_N = 0.01);

}  // namespace teleop::service::scene
