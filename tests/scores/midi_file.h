// A small Standard MIDI File reader for the tests: the notes of a .mid file in seconds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ph::testing {

// One sounding note: a note on paired with its note off (or note on with velocity 0).
struct MidiNote {
  int pitch = 60;     // MIDI note number
  int velocity = 64;  // of the note on, 1…127
  int channel = 0;    // 0…15
  int track = 0;      // index of the MTrk chunk, from 0
  std::int64_t onset_ticks = 0;
  std::int64_t release_ticks = 0;
  double onset_s = 0;    // seconds from the start of the file, through the tempo map
  double release_s = 0;  // >= onset_s

  std::string ToString() const;
};

// From `tick` on, a quarter note lasts `us_per_quarter` microseconds (meta event FF 51).
struct MidiTempo {
  std::int64_t tick = 0;
  double onset_s = 0;
  double us_per_quarter = 500000;
};

struct MidiFile {
  int format = 0;  // 0, 1 (or 2: read like 1)
  int track_count = 0;
  int ticks_per_quarter = 480;       // 0 when the division is SMPTE
  double ticks_per_second = 0;       // SMPTE division only (then the tempo map is ignored)
  std::vector<MidiTempo> tempo_map;  // sorted by tick, the first at tick 0; never empty
  std::vector<MidiNote> notes;       // sorted by onset, then pitch

  // Seconds at `tick` through the tempo map.
  double Seconds(std::int64_t tick) const;
};

// Parses the bytes of a Standard MIDI File. Throws ph::Error naming `name` and the byte
// offset on malformed input.
MidiFile ReadMidiFile(std::string_view bytes, const std::string& name);
MidiFile ReadMidiFile(const std::filesystem::path& path);

}  // namespace ph::testing
