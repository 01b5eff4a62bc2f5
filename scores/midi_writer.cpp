// Standard MIDI File writing: tempo map to ticks, note events per hand, chunk encoding.
#include "scores/midi_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "core/atomic_file.h"
#include "core/check.h"

namespace ph::scores {
namespace {

// One segment of constant tempo in the file: from `tick` (at `seconds` in the file's own
// time, which differs from the performance's by under half a tick) a quarter lasts `us`.
struct Segment {
  double performance_s;  // where the tempo change is in the performance
  int64_t tick;
  double seconds;
  uint32_t us;  // microseconds a quarter note, 24 bits
};

class TickMap {
 public:
  TickMap(const std::vector<TempoChange>& tempo_map) {
    uint32_t us_max = 1;
    for (const TempoChange& c : tempo_map) {
      const double bpm = c.bpm > 0 && std::isfinite(c.bpm) ? c.bpm : 120;
      const uint32_t us = static_cast<uint32_t>(std::clamp(std::lround(60e6 / bpm), 1L, 0xFFFFFFL));
      us_max = std::max(us_max, us);
      tempos_.push_back({std::max(0.0, c.onset_s), us});
    }
    if (tempos_.empty()) tempos_.push_back({0, 500000});
    tempos_.front().first = 0;
    ppq_ = static_cast<int>(std::clamp<int64_t>((us_max + 499) / 500, 960, 32767));
    // Each change falls on a tick; the next segment starts from the file's own time there, so
    // rounding never accumulates.
    for (const auto& [s, us] : tempos_) {
      if (segments_.empty()) {
        segments_.push_back({0, 0, 0, us});
        continue;
      }
      const int64_t tick = Ticks(s);
      if (tick == segments_.back().tick) {
        segments_.back().us = us;  // two changes within one tick: the later wins
        segments_.back().performance_s = s;
        continue;
      }
      segments_.push_back({s, tick, Seconds(tick), us});
    }
  }

  int ppq() const { return ppq_; }
  const std::vector<Segment>& segments() const { return segments_; }

  // The tick nearest performance time t (s), never before the segment holding t.
  int64_t Ticks(double t) const {
    auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                               [](double v, const Segment& s) { return v < s.performance_s; });
    const Segment& seg = *std::prev(it);
    const double ticks = (t - seg.seconds) * 1e6 / seg.us * ppq_;
    return seg.tick + std::max<int64_t>(0, std::llround(ticks));
  }

 private:
  double Seconds(int64_t tick) const {
    const Segment& seg = segments_.back();
    return seg.seconds + static_cast<double>(tick - seg.tick) * seg.us / ppq_ * 1e-6;
  }

  std::vector<std::pair<double, uint32_t>> tempos_;
  std::vector<Segment> segments_;
  int ppq_ = 960;
};

void PutU16(std::string* out, uint32_t v) {
  out->push_back(static_cast<char>(v >> 8));
  out->push_back(static_cast<char>(v));
}

void PutU32(std::string* out, uint32_t v) {
  PutU16(out, v >> 16);
  PutU16(out, v & 0xFFFF);
}

// Variable-length quantity: seven bits a byte, most significant first.
void PutVlq(std::string* out, uint64_t v) {
  PH_CHECK(v < (1u << 28));
  char bytes[4];
  int n = 0;
  do {
    bytes[n++] = static_cast<char>(v & 0x7F);
    v >>= 7;
  } while (v);
  while (n-- > 0)
    out->push_back(static_cast<char>(bytes[n] | (n > 0 ? 0x80 : 0)));
}

// One track's events: (tick, order, bytes), sorted before encoding. Order puts note offs
// before note ons at one tick, so a key struck again at its release sounds again.
struct Event {
  int64_t tick;
  int order;
  std::string bytes;
};

std::string TrackChunk(std::vector<Event> events) {
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return std::tie(a.tick, a.order) < std::tie(b.tick, b.order);
  });
  std::string body;
  int64_t last = 0;
  for (const Event& e : events) {
    PutVlq(&body, static_cast<uint64_t>(e.tick - last));
    body += e.bytes;
    last = e.tick;
  }
  PutVlq(&body, 0);
  body += std::string("\xFF\x2F\x00", 3);  // end of track
  std::string chunk = "MTrk";
  PutU32(&chunk, static_cast<uint32_t>(body.size()));
  return chunk + body;
}

std::string Meta(uint8_t type, const std::string& data) {
  std::string e{'\xFF', static_cast<char>(type)};
  PutVlq(&e, data.size());
  return e + data;
}

std::string HandTrack(const Performance& p, const TickMap& ticks, Hand hand) {
  const int channel = hand == Hand::kRight ? 0 : 1;
  std::vector<Event> events;
  events.push_back({0, 0, Meta(0x03, hand == Hand::kRight ? "Right hand" : "Left hand")});
  events.push_back({0, 1, {static_cast<char>(0xC0 | channel), 0}});  // acoustic grand piano
  for (const Note& n : p.notes) {
    if (n.hand != hand) continue;
    const char pitch = static_cast<char>(std::clamp(n.pitch, 0, 127));
    const char velocity = static_cast<char>(std::clamp(n.velocity, 1, 127));
    const int64_t on = ticks.Ticks(n.onset_s);
    const int64_t off = std::max(on + 1, ticks.Ticks(n.release_s));
    events.push_back({on, 3, {static_cast<char>(0x90 | channel), pitch, velocity}});
    events.push_back({off, 2, {static_cast<char>(0x80 | channel), pitch, 64}});
  }
  return TrackChunk(std::move(events));
}

}  // namespace

std::string MidiFileBytes(const Performance& performance) {
  const TickMap ticks(performance.tempo_map);
  std::string out = "MThd";
  PutU32(&out, 6);
  PutU16(&out, 1);  // format 1: simultaneous tracks
  PutU16(&out, 3);
  PutU16(&out, static_cast<uint32_t>(ticks.ppq()));

  std::vector<Event> conductor;
  if (!performance.title.empty()) conductor.push_back({0, 0, Meta(0x03, performance.title)});
  for (const Segment& s : ticks.segments()) {
    const std::string us{static_cast<char>(s.us >> 16), static_cast<char>(s.us >> 8),
                         static_cast<char>(s.us)};
    conductor.push_back({s.tick, 1, Meta(0x51, us)});
  }
  out += TrackChunk(std::move(conductor));
  out += HandTrack(performance, ticks, Hand::kRight);
  out += HandTrack(performance, ticks, Hand::kLeft);
  return out;
}

void WriteMidiFile(const std::filesystem::path& path, const Performance& performance) {
  WriteFileAtomically(path, MidiFileBytes(performance));
}

}  // namespace ph::scores
