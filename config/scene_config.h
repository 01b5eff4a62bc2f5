// Loads the look of a frame (config/scene/*.toml: piano, studio, cameras, player materials)
// into scene::SceneOptions, and writes the effective configuration back as TOML.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "scene/look.h"

namespace ph::config {

// Reads `path`. Missing keys keep the defaults of scene/look.h (which equal
// config/scene/default.toml); unknown keys, wrong types and values out of range throw
// ph::Error with file:line:col. Relative paths (environment map, image textures) are taken
// relative to the file's folder.
scene::SceneOptions LoadSceneOptions(const std::filesystem::path& path);

// The same for TOML text; `source_name` names it in errors, `base_dir` resolves paths.
scene::SceneOptions ParseSceneOptions(std::string_view text, const std::string& source_name,
                                      const std::filesystem::path& base_dir);

// The values of the bundled config/scene/default.toml (the defaults in code; a test checks
// that the file says the same).
scene::SceneOptions DefaultSceneOptions();

// Every key of `options` as TOML that ParseSceneOptions reads back to the same values: the
// effective configuration to write next to an output.
std::string SceneOptionsToToml(const scene::SceneOptions& options);

}  // namespace ph::config
