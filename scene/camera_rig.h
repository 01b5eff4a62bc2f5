// The camera presets: each frames the keys a piece uses (plus the hands above them) for an
// image of a given aspect, from its own direction.
#pragma once

#include <array>
#include <string>

#include "raytrace/camera.h"
#include "scene/look.h"
#include "solver/keyboard.h"

namespace ph::scene {

// "overhead", "player", "side", "closeup-right"; ph::Error naming the choices otherwise.
CameraPreset ParseCameraPreset(const std::string& name);
std::string CameraPresetName(CameraPreset preset);

const CameraPresetOptions& PresetOptions(const CameraRigOptions& options, CameraPreset preset);

// The box a preset frames, in K (m): the keys from `lowest_pitch` to `highest_pitch` widened by
// options.margin_semitones (closeup-right: only the top closeup_span_semitones of the range),
// from their fronts to the hinge, reaching the preset's reach_toward_player_m in front,
// reach_behind_m behind the hinge and reach_above_m above the white tops. The eight corners, each
// (x, y, z).
std::array<Eigen::Vector3d, 8> FramedBox(CameraPreset preset, const CameraRigOptions& options,
                                         const solver::Keyboard& keyboard, int lowest_pitch,
                                         int highest_pitch);

// A camera framing FramedBox for an image of `aspect` = width / height: looking at the box
// from the preset's azimuth and elevation, as close as the margin allows with every corner in
// the image, the box's image centred. Pitches are clamped to 21..108 and swapped if reversed.
raytrace::CameraParams FrameCamera(CameraPreset preset, const CameraRigOptions& options,
                                   const solver::Keyboard& keyboard,
                                   const raytrace::Transform& X_WK, int lowest_pitch,
                                   int highest_pitch, double aspect);

}  // namespace ph::scene
