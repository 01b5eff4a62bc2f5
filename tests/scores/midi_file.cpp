// Standard MIDI File parsing: header, tracks, running status, tempo map, note pairing.
#include "tests/scores/midi_file.h"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "core/error.h"

namespace ph::testing {
namespace {

// A cursor over the file's bytes that throws with the byte offset when it runs out.
class Bytes {
 public:
  Bytes(std::string_view data, const std::string& name) : data_(data), name_(name) {}

  std::size_t offset() const { return pos_; }
  bool AtEnd() const { return pos_ >= data_.size(); }

  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(name_ + ": byte " + std::to_string(pos_) + ": " + what);
  }
  std::uint8_t U8() {
    if (pos_ >= data_.size()) Fail("unexpected end of file");
    return static_cast<std::uint8_t>(data_[pos_++]);
  }
  std::uint32_t U16() { return (std::uint32_t{U8()} << 8) | U8(); }
  std::uint32_t U32() { return (U16() << 16) | U16(); }
  // Variable-length quantity: at most four bytes of seven bits each.
  std::uint32_t Vlq() {
    std::uint32_t value = 0;
    for (int i = 0; i < 4; ++i) {
      const std::uint8_t b = U8();
      value = (value << 7) | (b & 0x7f);
      if ((b & 0x80) == 0) return value;
    }
    Fail("variable-length quantity longer than 4 bytes");
  }
  std::string_view Take(std::size_t n) {
    if (n > data_.size() - pos_) Fail("chunk or event runs past the end of the file");
    const std::string_view s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }

 private:
  std::string_view data_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

struct RawTempo {
  std::int64_t tick;
  double us_per_quarter;
};

// Reads one MTrk chunk's events, appending its notes (in ticks) and tempo events.
void ReadTrack(std::string_view chunk, int track, const std::string& name,
               std::vector<MidiNote>& notes, std::vector<RawTempo>& tempos) {
  Bytes in(chunk, name);
  std::int64_t tick = 0;
  int status = 0;  // running status; 0 = none
  // Open notes per (channel, pitch), first in first out, as indices into `notes`.
  std::map<std::pair<int, int>, std::deque<std::size_t>> open;
  auto close = [&](int channel, int pitch) {
    auto it = open.find({channel, pitch});
    if (it == open.end() || it->second.empty()) return;  // stray note off: ignore
    notes[it->second.front()].release_ticks = tick;
    it->second.pop_front();
  };
  while (!in.AtEnd()) {
    tick += in.Vlq();
    int byte = in.U8();
    if (byte == 0xff) {  // meta event; cancels running status
      status = 0;
      const int type = in.U8();
      const std::string_view data = in.Take(in.Vlq());
      if (type == 0x51) {
        if (data.size() != 3) in.Fail("set-tempo meta event with length other than 3");
        const auto b = [&](int i) {
          return static_cast<std::uint32_t>(static_cast<std::uint8_t>(data[i]));
        };
        const std::uint32_t us = (b(0) << 16) | (b(1) << 8) | b(2);
        if (us == 0) in.Fail("set-tempo meta event of 0 microseconds per quarter");
        tempos.push_back({tick, static_cast<double>(us)});
      } else if (type == 0x2f) {
        break;  // end of track
      }
      continue;
    }
    if (byte == 0xf0 || byte == 0xf7) {  // sysex; cancels running status
      status = 0;
      in.Take(in.Vlq());
      continue;
    }
    if (byte & 0x80) {
      if (byte >= 0xf0) in.Fail("unsupported system message in a track");
      status = byte;
      byte = -1;  // the first data byte is still to come
    } else if (status == 0) {
      in.Fail("data byte without a running status");
    }
    const int kind = status & 0xf0;
    const int channel = status & 0x0f;
    const int data_bytes = (kind == 0xc0 || kind == 0xd0) ? 1 : 2;
    const int d1 = byte >= 0 ? byte : in.U8();
    const int d2 = data_bytes == 2 ? in.U8() : 0;
    if ((d1 | d2) & 0x80) in.Fail("data byte with the high bit set");
    if (kind == 0x90 && d2 > 0) {
      MidiNote note;
      note.pitch = d1;
      note.velocity = d2;
      note.channel = channel;
      note.track = track;
      note.onset_ticks = tick;
      note.release_ticks = -1;
      open[{channel, d1}].push_back(notes.size());
      notes.push_back(note);
    } else if (kind == 0x80 || kind == 0x90) {
      close(channel, d1);
    }
  }
  // Notes never switched off sound to the end of their track.
  for (auto& [key, queue] : open) {
    for (std::size_t i : queue)
      notes[i].release_ticks = tick;
  }
}

}  // namespace

std::string MidiNote::ToString() const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "pitch %d, %.4f-%.4f s (ticks %lld-%lld), track %d channel %d",
                pitch, onset_s, release_s, static_cast<long long>(onset_ticks),
                static_cast<long long>(release_ticks), track, channel);
  return buf;
}

double MidiFile::Seconds(std::int64_t tick) const {
  if (ticks_per_second > 0) return static_cast<double>(tick) / ticks_per_second;
  // The last tempo change at or before `tick`.
  auto it = std::upper_bound(tempo_map.begin(), tempo_map.end(), tick,
                             [](std::int64_t t, const MidiTempo& m) { return t < m.tick; });
  const MidiTempo& m = *std::prev(it);
  return m.onset_s + static_cast<double>(tick - m.tick) * m.us_per_quarter * 1e-6 /
                         static_cast<double>(ticks_per_quarter);
}

MidiFile ReadMidiFile(std::string_view bytes, const std::string& name) {
  Bytes in(bytes, name);
  MidiFile file;
  // Header chunk: format, number of tracks, division.
  if (in.Take(4) != "MThd") in.Fail("not a Standard MIDI File (no MThd header)");
  const std::uint32_t header_length = in.U32();
  if (header_length < 6) in.Fail("MThd header shorter than 6 bytes");
  file.format = static_cast<int>(in.U16());
  const int declared_tracks = static_cast<int>(in.U16());
  const std::uint32_t division = in.U16();
  in.Take(header_length - 6);
  if (file.format > 2) in.Fail("unknown MIDI file format " + std::to_string(file.format));
  if (division & 0x8000) {
    const int fps = 256 - static_cast<int>(division >> 8);
    const int ticks_per_frame = static_cast<int>(division & 0xff);
    if (fps <= 0 || ticks_per_frame == 0) in.Fail("bad SMPTE division");
    file.ticks_per_quarter = 0;
    file.ticks_per_second = fps == 29 ? 29.97 * ticks_per_frame : fps * ticks_per_frame;
  } else {
    if (division == 0) in.Fail("division of 0 ticks per quarter note");
    file.ticks_per_quarter = static_cast<int>(division);
  }

  // Track chunks; chunks of other types are skipped, as the standard asks.
  std::vector<RawTempo> tempos;
  int track = 0;
  while (!in.AtEnd() && track < declared_tracks) {
    const std::string_view type = in.Take(4);
    const std::string_view chunk = in.Take(in.U32());
    if (type != "MTrk") continue;
    ReadTrack(chunk, track++, name, file.notes, tempos);
  }
  file.track_count = track;

  // Tempo map: all set-tempo events of all tracks, in tick order, 120 bpm until the first.
  std::stable_sort(tempos.begin(), tempos.end(),
                   [](const RawTempo& a, const RawTempo& b) { return a.tick < b.tick; });
  file.tempo_map.push_back({0, 0, 500000});
  for (const RawTempo& t : tempos) {
    if (t.tick == file.tempo_map.back().tick) {
      file.tempo_map.back().us_per_quarter = t.us_per_quarter;
      continue;
    }
    MidiTempo m;
    m.tick = t.tick;
    m.onset_s = file.Seconds(t.tick);
    m.us_per_quarter = t.us_per_quarter;
    file.tempo_map.push_back(m);
  }

  for (MidiNote& n : file.notes) {
    n.onset_s = file.Seconds(n.onset_ticks);
    n.release_s = file.Seconds(n.release_ticks);
  }
  std::stable_sort(file.notes.begin(), file.notes.end(), [](const MidiNote& a, const MidiNote& b) {
    return std::tie(a.onset_ticks, a.pitch) < std::tie(b.onset_ticks, b.pitch);
  });
  return file;
}

MidiFile ReadMidiFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open the MIDI file");
  std::ostringstream s;
  s << in.rdbuf();
  return ReadMidiFile(s.str(), path.string());
}

}  // namespace ph::testing
