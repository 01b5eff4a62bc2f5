// libFuzzer target of the score reader: any bytes are read or refused with ph::Error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "core/error.h"
#include "scores/reader.h"

namespace {

// The promises of scores/performance.h; a broken one is a finding like a crash.
void CheckPerformance(const ph::scores::Performance& p) {
  const auto fail = [](const char* what) {
    std::fprintf(stderr, "reader_fuzzer: %s\n", what);
    std::abort();
  };
  if (p.tempo_map.empty()) fail("empty tempo map");
  if (!std::isfinite(p.duration_s)) fail("non-finite duration");
  for (const ph::scores::TempoChange& t : p.tempo_map) {
    if (!std::isfinite(t.onset_s) || !std::isfinite(t.bpm) || !(t.bpm > 0)) {
      fail("non-finite or non-positive tempo");
    }
  }
  for (const ph::scores::Note& n : p.notes) {
    if (!std::isfinite(n.onset_s) || !std::isfinite(n.release_s)) fail("non-finite note time");
    if (!(n.release_s > n.onset_s)) fail("note released before it is pressed");
    if (n.pitch < 0 || n.pitch > 127) fail("pitch outside MIDI 0..127");
    if (n.velocity < 1 || n.velocity > 127) fail("velocity outside 1..127");
    if (n.finger && (*n.finger < 1 || *n.finger > 5)) fail("finger outside 1..5");
  }
}

}  // namespace

// Anything but ph::Error escaping (another exception, a crash, a sanitizer report, a hang,
// a broken promise of Performance) is a finding.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    CheckPerformance(ph::scores::ReadPerformanceFromBytes(bytes, "fuzz.xml"));
  } catch (const ph::Error&) {
    // A refusal with file:line:col is the expected outcome for bad input.
  }
  return 0;
}
