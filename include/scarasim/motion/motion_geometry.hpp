// The geometry of a motion entry: the tip paths it runs along and where it leaves the tip. Used by the
// planner to build segments and by validate_motion to check a motion list before anything is planned.
#pragma once

#include <string>
#include <vector>

#include "scarasim/model/robot_model.hpp"
#include "scarasim/motion/motion_spec.hpp"
#include "scarasim/motion/path.hpp"

namespace scarasim {

/// "motion[2]": the key of entry `index` of a motion list, as the task format names it.
std::string motion_key(size_t index);

/// The tip paths of a Cartesian motion entry starting at `tip` [m]: one path, or one per leg where a
/// polyline or rectangle stops at its corners (corner_radius 0). Throws InputError keyed by the entry
/// ("motion[2].center") when the geometry contradicts itself: an arc target off the circle through the
/// tip, a circle of radius 0 or one whose radius does not match, a tip off the rectangle's corners, a
/// fillet that does not fit.
std::vector<Path> tip_paths(const MotionSpec& motion, size_t index, const Vec2& tip);

/// Where the tip is [m] after motion entry `motion`, starting at `tip`.
Vec2 end_tip(const RobotModel& model, const MotionSpec& motion, const Vec2& tip);

/// "(0.3, 0.1)" with 6 significant digits, for messages.
std::string point_text(const Vec2& p);

}  // namespace scarasim
