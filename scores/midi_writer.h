// A Performance as a Standard MIDI File: what the movie's sound track is rendered from.
#pragma once

#include <filesystem>
#include <string>

#include "scores/performance.h"

namespace ph::scores {

// Format 1 with three tracks: 0 the conductor (title, the tempo map), 1 the right hand
// (channel 1), 2 the left hand (channel 2), each hand an acoustic grand piano. The tempo map
// follows Performance::tempo_map, and every note on and off falls on the tick nearest its
// onset_s / release_s through that tempo map, so the file's seconds agree with the
// performance's to half a tick. The division is chosen so that a tick lasts at most 0.5 ms
// at the slowest tempo (at least 960 ticks a quarter note, at most 32767).
std::string MidiFileBytes(const Performance& performance);

// Writes MidiFileBytes under a temporary name and renames it into place; throws ph::Error
// naming `path` when it cannot.
void WriteMidiFile(const std::filesystem::path& path, const Performance& performance);

}  // namespace ph::scores
