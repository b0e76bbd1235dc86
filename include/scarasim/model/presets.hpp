// Robot presets of the ABB IRB 910SC family (joints 1-2).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scarasim/model/robot_model.hpp"

namespace scarasim {

struct Preset {
    std::string name;         ///< e.g. "irb910sc-0.55"
    std::string description;  ///< one line, says which figures are public and which assumed
    RobotParameters parameters;
};

/// All presets, the default first.
const std::vector<Preset>& presets();
/// The preset of that name, or nullopt.
std::optional<RobotParameters> find_preset(const std::string& name);
/// Name of the default preset ("irb910sc-0.55").
const std::string& default_preset_name();

}  // namespace scarasim
