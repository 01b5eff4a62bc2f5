// Loads the look of a frame (config/scene/*.toml: piano, studio, cameras, player materials)
// into scene::SceneOptions, and writes the effective configuration back as TOML.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "raytrace/render.h"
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

// What `pianohands render --preset NAME` (and `compare`) set unless a flag says otherwise
// (config/render/presets.toml).
struct RenderPreset {
  enum class Skin {
    kSubsurface,  // the skin slot as the scene file says: the random walk under the surface
    kSurface,     // scene::SurfaceSkin: the same colour and coat without the walk (previews)
  };
  int width = 640, height = 360;  // image size, px
  int spp = 16;                   // samples per pixel (the maximum with adaptive sampling)
  int max_depth = 4;              // the longest path, segments
  double fps = 30;                // frames per second
  bool denoise = false;           // denoise every frame (the EXR keeps the raw beauty too)
  // The denoiser's regression stage (raytrace::DenoiseOptions::regression), over the à-trous
  // passes: cleaner, but several times their cost.
  bool denoise_regression = true;
  Skin skin = Skin::kSubsurface;
  double shutter_deg = 0;  // motion blur: the shutter angle, deg of the frame interval (0: off)
  int shutter_steps = 3;   // times per frame the moving geometry is posed at (2.. with a shutter)
  raytrace::AdaptiveOptions adaptive;  // off unless adaptive.enabled
  // What adaptive sampling measures each pixel's error by (adaptive.error): the beauty's own
  // σ_mean, or the denoiser's estimate of its output's error (raytrace::DenoisedRelativeErrors,
  // optionally cross-validated; needs denoise and denoise_regression).
  enum class AdaptiveError { kBeauty, kDenoised, kDenoisedCrossValidated };
  AdaptiveError adaptive_error = AdaptiveError::kBeauty;
};

// Presets by name.
using RenderPresets = std::map<std::string, RenderPreset>;

// Reads a presets file: a table per preset. A preset of the bundled ones keeps their values for
// the keys it leaves out, a new one those of "preview". Unknown keys, wrong types and values
// out of range throw ph::Error with file:line:col.
RenderPresets LoadRenderPresets(const std::filesystem::path& path);
RenderPresets ParseRenderPresets(std::string_view text, const std::string& source_name);

// The bundled presets, test, preview, film and film-adaptive (a test checks that config/render/presets.toml
// says the same).
RenderPresets DefaultRenderPresets();

// Every key of every preset as TOML that ParseRenderPresets reads back to the same values.
std::string RenderPresetsToToml(const RenderPresets& presets);

}  // namespace ph::config
