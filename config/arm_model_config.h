// Loads an arm-hand model file (config/hand/*.toml) into solver::ArmModelOptions.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "solver/arm_model.h"

namespace ph::config {

// Reads `path`. A top-level `base = "other.toml"` (relative to the file) is read first and
// this file's keys override it, so a small hand is one line over default.toml. Missing keys
// keep the defaults of ArmModelOptions; unknown keys, wrong types and inconsistent joint
// parameters throw ph::Error with file:line:col.
solver::ArmModelOptions LoadArmModelOptions(const std::filesystem::path& path);

// The same for TOML text; `source_name` names it in errors, `base_dir` resolves `base`.
solver::ArmModelOptions ParseArmModelOptions(std::string_view text, const std::string& source_name,
                                             const std::filesystem::path& base_dir);

}  // namespace ph::config
