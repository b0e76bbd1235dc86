// The INI form of the task format: where each key of an INI section goes in the YAML layout, and how a
// key of the YAML layout is written in INI (for messages). One table drives both directions:
//   [robot] viscous          <-> robot.friction.viscous       [simulate] kp        <-> simulate.gains.kp
//   [controller_model] ...   <-> simulate.controller_model... [simulate] initial_q <-> simulate.initial.q
//   [link2] mass             <-> robot.links[1].mass          [motion.3] to_q      <-> motion[2].to.q
//   [controller_link1] com   <-> simulate.controller_model.links[0].com
//   [drive1] viscous        <-> robot.drives[0].friction.viscous
//   [motion.3] to, elbow     <-> motion[2].to.xy, motion[2].to.elbow (a joint move's target)
// Keys before the first section are top-level keys; every other key of a section is section.key.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scarasim/io/config_tree.hpp"

namespace scarasim {

/// The YAML path (map keys below the root) of `key` in INI section `section` ("" before the first
/// section); nullopt for an unknown section. Numbered sections ([motion.N], [linkN],
/// [controller_linkN]) are lists in YAML and handled by the reader; this takes the others.
std::optional<std::vector<std::string>> yaml_path_of(const std::string& section, const std::string& key);

/// The YAML path of a key of a [motion.N] section below that motion: to_q -> {to, q}, else {key}. (A
/// joint move's `to` and `elbow` become to.xy and to.elbow once its type is known: joint_target_path.)
std::vector<std::string> motion_path_of(const std::string& key);
/// The YAML path of a key of a [driveN] section below that drive: viscous -> {friction, viscous},
/// coulomb -> {friction, coulomb}, else {key}.
std::vector<std::string> drive_path_of(const std::string& key);
/// to -> {to, xy}, elbow -> {to, elbow}: the keys a joint move's target is made of.
std::optional<std::vector<std::string>> joint_target_path(const std::string& key);

/// A key of the YAML layout as the INI form writes it: "motion[2].to.q" -> "[motion.3] to_q",
/// "robot.links[1].mass" -> "[link2] mass", "simulate.gains.kp" -> "[simulate] kp". Never throws: a
/// key it does not recognise is returned as it is.
std::string ini_key_of(const std::string& yaml_key);

/// The same, naming the motion sections as the file wrote them (`root` from parse_ini: [motion.10]
/// for motion[0] when the file numbers its motions 10, 20, ...).
std::string ini_key_of(const std::string& yaml_key, const ConfigNode& root);

}  // namespace scarasim
