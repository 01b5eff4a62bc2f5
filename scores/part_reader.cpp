// Walking the <measure> elements of one part: divisions, durations, chords, backup/forward,
// grace notes, ties, fingering, tempo, dynamics and repeat marks.
#include "scores/part_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <utility>

#include "core/error.h"
#include "scores/xml_values.h"

namespace ph::scores {
namespace {

// A number for a message: %g, never hundreds of digits.
std::string Formatted(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A file's text for a message, cut short when long.
std::string Shortened(const std::string& text) {
  constexpr std::size_t kMax = 24;
  return text.size() <= kMax ? text : text.substr(0, kMax) + "...";
}

constexpr double kEps = 1e-9;
// MuseScore 3 counts 480 ticks a quarter note and takes a <duration> up to 3 ticks off its
// note's type for a rounding error.
constexpr double kTypeRoundingQuarters = 3.0 / 480;
// `times` of a repeat beyond this is a mistake or an attack; capped with a warning.
constexpr int kMaxRepeatTimes = 64;
// Tempos outside this range (quarter notes per minute) are typos and are ignored; they would
// stretch the performance to years or squeeze it to nothing.
constexpr double kMinBpm = 1;
constexpr double kMaxBpm = 10000;

class PartReader {
 public:
  PartReader(const Part& info, const DocContext& ctx, const PartOptions& options)
      : ctx_(ctx), options_(options) {
    part_.info = info;
  }

  WrittenPart Read(const std::vector<MeasureNodes>& measures) {
    for (const MeasureNodes& m : measures)
      ReadMeasure(m);
    return std::move(part_);
  }

 private:
  // The <duration> child of a note, backup or forward (`owner`) in quarter notes.
  double Quarters(pugi::xml_node owner, pugi::xml_node duration) {
    if (!duration) {
      throw Error(ctx_.At(owner), "<" + std::string(owner.name()) + "> has no <duration>");
    }
    const std::string text = TextOf(duration);
    const auto v = NumberOf(text);
    if (!v) throw Error(ctx_.At(duration), "<duration> \"" + text + "\" is not a number");
    if (*v < 0) throw Error(ctx_.At(duration), "negative <duration> " + text);
    if (*v == 0) return 0;
    double q = 0;
    if (divisions_) {
      q = *v / *divisions_;
    } else {
      // As MuseScore does, a note can still be timed by its <type> (with a warning); without
      // one, or with strict_divisions, the missing <divisions> is an error.
      const double typed = options_.strict_divisions ? 0 : QuartersOfNoteType(owner);
      if (typed <= 0) {
        throw Error(ctx_.At(owner), "<" + std::string(owner.name()) +
                                        "> has a duration but no <divisions> was given before it");
      }
      if (!warned_divisions_) {
        ctx_.Warn(owner,
                  "no <divisions> before this note; durations are taken from the note types");
        warned_divisions_ = true;
      }
      q = typed;
    }
    if (q > kMaxMeasureQuarters) {
      throw Error(ctx_.At(duration), "absurd <duration> " + Shortened(text) + " (" + Formatted(q) +
                                         " quarter notes, more than " +
                                         Formatted(kMaxMeasureQuarters) + ")");
    }
    return q;
  }

  void Advance(double q, pugi::xml_node at) {
    time_ += q;
    if (time_ > kMaxMeasureQuarters) {
      throw Error(ctx_.At(at), "the measure grows past " +
                                   std::to_string(static_cast<int>(kMaxMeasureQuarters)) +
                                   " quarter notes; the durations are corrupt");
    }
    max_time_ = std::max(max_time_, time_);
  }

  void ReadAttributes(pugi::xml_node attributes) {
    if (pugi::xml_node d = attributes.child("divisions")) {
      const auto v = NumberOf(TextOf(d));
      if (!v || *v <= 0 || *v > 1e9) {
        throw Error(ctx_.At(d), "<divisions> must be a positive number, not \"" + TextOf(d) + "\"");
      }
      divisions_ = *v;
    }
    if (pugi::xml_node s = attributes.child("staves")) {
      const int staves = IntOr(TextOf(s), 1);
      if (staves >= 1 && staves <= 16) part_.info.staves = std::max(part_.info.staves, staves);
    }
    if (pugi::xml_node t = attributes.child("time")) {
      // beats may be "3+2"; sum the terms.
      double beats = 0;
      const std::string b = TextOf(t.child("beats"));
      for (std::size_t i = 0; i < b.size();) {
        char* end = nullptr;
        const double v = std::strtod(b.c_str() + i, &end);
        if (end == b.c_str() + i) {
          ++i;
          continue;
        }
        if (std::isfinite(v)) beats += v;
        i = static_cast<std::size_t>(end - b.c_str());
      }
      const auto beat_type = NumberOf(TextOf(t.child("beat-type")));
      if (beats > 0 && beat_type && *beat_type > 0 && beats * 4 / *beat_type <= kMaxMeasureQuarters)
        time_signature_q_ = beats * 4 / *beat_type;
    }
    // A transposing instrument writes notes away from where they sound; keys are pressed
    // for the sounding pitch.
    if (pugi::xml_node t = attributes.child("transpose")) {
      const int chromatic = std::clamp(IntOr(TextOf(t.child("chromatic")), 0), -48, 48);
      const int octaves = std::clamp(IntOr(TextOf(t.child("octave-change")), 0), -4, 4);
      transpose_ = chromatic + 12 * octaves;
    }
    for (pugi::xml_node clef : attributes.children("clef")) {
      if (saw_clef_) break;
      if (clef.attribute("number").as_int(1) != 1) continue;
      saw_clef_ = true;
      part_.bass_clef = TextOf(clef.child("sign")) == "F";
    }
  }

  void ReadSound(pugi::xml_node sound, WrittenMeasure* m) {
    if (pugi::xml_attribute a = sound.attribute("tempo")) {
      const auto bpm = NumberOf(Trim(a.value()));
      if (bpm && *bpm >= kMinBpm && *bpm <= kMaxBpm) {
        m->tempos.push_back({time_, *bpm});
      } else {
        ctx_.Warn(sound, std::string("ignoring tempo=\"") + a.value() + "\"");
      }
    }
    if (pugi::xml_attribute a = sound.attribute("dynamics")) {
      const auto pct = NumberOf(Trim(a.value()));
      if (pct && *pct >= 0) {
        // MusicXML: a percentage of the forte velocity 90.
        m->velocities.push_back({time_, std::clamp(std::round(*pct * 0.9), 1.0, 127.0)});
      }
    }
    MeasureFlow& f = m->flow;
    if (sound.attribute("segno")) f.segno = sound.attribute("segno").value();
    if (sound.attribute("coda")) f.coda = sound.attribute("coda").value();
    if (sound.attribute("dalsegno")) f.dalsegno = sound.attribute("dalsegno").value();
    if (sound.attribute("tocoda")) f.tocoda = sound.attribute("tocoda").value();
    if (sound.attribute("dacapo"))
      f.dacapo = std::string(sound.attribute("dacapo").value()) == "yes";
    if (sound.attribute("fine")) f.fine = true;
  }

  // How far from the current position a direction's tempo and dynamics take effect, in
  // quarter notes: its <offset> when that says sound="yes" (MusicXML: by default an offset
  // moves only the printed direction), overridden by an <offset> of its <sound>. MuseScore 3
  // ignores both (it plays every such mark at the current position).
  double SoundOffset(pugi::xml_node dir) {
    pugi::xml_node offset;
    if (pugi::xml_node own = dir.child("offset");
        own && Trim(own.attribute("sound").value()) == "yes") {
      offset = own;
    }
    for (pugi::xml_node sound : dir.children("sound")) {
      if (pugi::xml_node own = sound.child("offset")) offset = own;
    }
    if (!offset || !divisions_) return 0;
    const auto v = NumberOf(TextOf(offset));
    if (!v || std::fabs(*v / *divisions_) > kMaxMeasureQuarters) {
      ctx_.Warn(offset, "ignoring <offset> \"" + Shortened(TextOf(offset)) + "\"");
      return 0;
    }
    return *v / *divisions_;
  }

  void ReadDirection(pugi::xml_node dir, WrittenMeasure* m) {
    // The marks are read at the offset position; the measure's end clamps them (ReadMeasure).
    const double here = time_;
    time_ = std::max(0.0, time_ + SoundOffset(dir));
    ReadDirectionHere(dir, m);
    time_ = here;
  }

  void ReadDirectionHere(pugi::xml_node dir, WrittenMeasure* m) {
    const std::size_t tempos_before = m->tempos.size();
    const std::size_t velocities_before = m->velocities.size();
    for (pugi::xml_node sound : dir.children("sound"))
      ReadSound(sound, m);
    for (pugi::xml_node type : dir.children("direction-type")) {
      if (m->tempos.size() == tempos_before) {
        for (pugi::xml_node metro : type.children("metronome"))
          ReadMetronome(metro, m);
      }
      if (m->velocities.size() == velocities_before) {
        for (pugi::xml_node dyn : type.children("dynamics")) {
          for (pugi::xml_node mark : dyn.children()) {
            const int v = VelocityOfDynamicsMark(mark.name());
            if (v > 0) m->velocities.push_back({time_, static_cast<double>(v)});
          }
        }
      }
    }
  }

  // beat-unit (with dots) = per-minute, as quarter notes per minute. A metric modulation
  // (two beat-units) says nothing about the absolute tempo and is ignored.
  void ReadMetronome(pugi::xml_node metro, WrittenMeasure* m) {
    double unit = 0;
    double dot_value = 0;
    int units = 0;
    for (pugi::xml_node c : metro.children()) {
      const std::string name = c.name();
      if (name == "beat-unit") {
        ++units;
        unit = QuartersOfType(TextOf(c));
        dot_value = unit / 2;
      } else if (name == "beat-unit-dot" && units == 1) {
        // Each dot adds half of what the previous one added.
        unit += dot_value;
        dot_value /= 2;
      }
    }
    const auto per_minute = FirstNumberIn(TextOf(metro.child("per-minute")));
    if (units != 1 || unit <= 0 || !per_minute || *per_minute <= 0) return;
    const double bpm = *per_minute * unit;
    if (bpm >= kMinBpm && bpm <= kMaxBpm) m->tempos.push_back({time_, bpm});
  }

  void ReadBarline(pugi::xml_node bar, WrittenMeasure* m) {
    MeasureFlow& f = m->flow;
    if (pugi::xml_node rep = bar.child("repeat")) {
      const std::string dir = rep.attribute("direction").value();
      if (dir == "forward") f.repeat_forward = true;
      if (dir == "backward") {
        f.repeat_times = 2;
        if (pugi::xml_attribute t = rep.attribute("times")) {
          // Read as a number first: IntOr gives up past 1e6 and would quietly play twice.
          const auto v = NumberOf(Trim(t.value()));
          const bool huge = v && *v > kMaxRepeatTimes;
          const int times = huge ? kMaxRepeatTimes : IntOr(Trim(t.value()), 2);
          f.repeat_times_given = true;
          f.repeat_times = std::clamp(times, 1, kMaxRepeatTimes);
          if (huge) {
            ctx_.Warn(rep, "repeat times=\"" + std::string(t.value()) + "\" capped at " +
                               std::to_string(kMaxRepeatTimes));
          }
        }
      }
    }
    if (pugi::xml_node end = bar.child("ending")) {
      const std::string type = end.attribute("type").value();
      if (type == "start") {
        f.ending_starts = true;
        f.ending.clear();
        const std::string numbers = end.attribute("number").value();
        for (std::size_t i = 0; i < numbers.size();) {
          if (!std::isdigit(static_cast<unsigned char>(numbers[i]))) {
            ++i;
            continue;
          }
          std::size_t j = i;
          while (j < numbers.size() && std::isdigit(static_cast<unsigned char>(numbers[j])))
            ++j;
          const int n = IntOr(numbers.substr(i, j - i), 0);
          if (n >= 1 && n <= kMaxRepeatTimes) f.ending.push_back(n);
          i = j;
        }
      } else if (type == "stop" || type == "discontinue") {
        f.ending_ends = true;
      }
    }
  }

  void ReadNote(pugi::xml_node note, WrittenMeasure* m) {
    const bool grace = static_cast<bool>(note.child("grace"));
    const bool chord = static_cast<bool>(note.child("chord"));
    double q = 0;
    if (!grace) {
      if (pugi::xml_node d = note.child("duration")) {
        q = Quarters(note, d);
        // Exporters round a tuplet's durations to whole divisions (7 × 17/240 for a septuplet
        // of an eighth); as MuseScore 3 does, a duration within 3/480 of a quarter note of
        // what the <type>, dots and time-modification give is that rounding, and the type wins.
        const double typed = QuartersOfNoteType(note);
        if (q > 0 && typed > 0 && std::fabs(typed - q) <= kTypeRoundingQuarters) q = typed;
      } else {
        q = QuartersOfNoteType(note);
        ctx_.Warn(note, q > 0 ? "a note without <duration>; timed by its <type>"
                              : "a note without <duration> or <type>; it takes no time");
      }
    }
    const int staff = std::clamp(IntOr(TextOf(note.child("staff")), 1), 1, 16);
    const int voice = IntOr(TextOf(note.child("voice")), 1);
    // Grace notes lean on the next chord of their voice, whichever staff it is on.
    const int voice_key = voice;
    const double onset = chord && !grace ? last_onset_ : time_;
    if (!chord) {
      ++chord_count_;
      if (!grace) last_onset_ = time_;
    }
    if (!grace && !chord) Advance(q, note);

    pugi::xml_node pitch = note.child("pitch");
    // Cue-sized notes sound too: piano exporters write small notes (cadenzas) as <cue/>, and
    // MuseScore plays them.
    const bool sounds = pitch && !note.child("rest");
    if (!grace && !chord) {
      // A real note ends the run of grace notes before it in its voice; before a rest they
      // follow the chord before them instead, as MuseScore attaches them.
      std::vector<std::size_t>& pending = pending_graces_[voice_key];
      const auto last = last_chord_.find(voice_key);
      for (std::size_t i : pending) {
        if (sounds) {
          m->notes[i].principal = chord_count_;
        } else if (last != last_chord_.end() && last->second >= 0) {
          m->notes[i].principal = last->second;
          m->notes[i].after_grace = true;
        }
      }
      pending.clear();
      last_chord_[voice_key] = sounds ? chord_count_ : -1;
    }
    if (!sounds) return;

    WrittenNote n;
    n.pitch = ReadPitch(pitch);
    n.onset_q = onset;
    n.duration_q = q;
    n.staff = staff;
    n.voice = voice;
    n.grace = grace;
    // MuseScore plays a slashed eighth as an acciaccatura, other grace notes as appoggiaturas.
    const std::string type = TextOf(note.child("type"));
    n.acciaccatura = grace &&
                     std::string(note.child("grace").attribute("slash").value()) == "yes" &&
                     (type.empty() || type == "eighth");
    n.chord = chord_count_;
    n.where = ctx_.At(note);
    for (pugi::xml_node c = note.child("dot"); c; c = c.next_sibling("dot"))
      ++n.dots;
    for (pugi::xml_node tie : note.children("tie"))
      ReadTie(tie.attribute("type").value(), &n);
    for (pugi::xml_node notations : note.children("notations")) {
      for (pugi::xml_node tied : notations.children("tied"))
        ReadTie(tied.attribute("type").value(), &n);
      for (pugi::xml_node technical : notations.children("technical"))
        ReadFingering(technical, note, &n);
    }
    if (pugi::xml_attribute d = note.attribute("dynamics")) {
      const auto pct = NumberOf(Trim(d.value()));
      if (pct && *pct >= 0)
        n.velocity = static_cast<int>(std::clamp(std::round(*pct * 0.9), 1.0, 127.0));
    }
    if (n.pitch < 0 || n.pitch > 127) {
      ctx_.Warn(note, "pitch " + std::to_string(n.pitch) + " is not a MIDI note (0-127); dropped");
      return;
    }
    if (n.pitch < 21 || n.pitch > 108) {
      ctx_.Warn(note, "pitch " + std::to_string(n.pitch) + " is outside the piano's keys (21-108)");
    }
    if (grace) pending_graces_[voice_key].push_back(m->notes.size());
    m->notes.push_back(n);
  }

  static void ReadTie(const std::string& type, WrittenNote* n) {
    if (type == "start" || type == "continue") n->tie_start = true;
    if (type == "stop" || type == "continue") n->tie_stop = true;
  }

  int ReadPitch(pugi::xml_node pitch) {
    static const int kSemitone[7] = {9, 11, 0, 2, 4, 5, 7};  // A B C D E F G
    const std::string step = TextOf(pitch.child("step"));
    if (step.size() != 1 || std::toupper(static_cast<unsigned char>(step[0])) < 'A' ||
        std::toupper(static_cast<unsigned char>(step[0])) > 'G') {
      throw Error(ctx_.At(pitch), "<step> must be one of A-G, not \"" + step + "\"");
    }
    const auto octave = NumberOf(TextOf(pitch.child("octave")));
    if (!octave || *octave < -1 || *octave > 12) {
      throw Error(ctx_.At(pitch),
                  "<octave> must be 0-9, not \"" + TextOf(pitch.child("octave")) + "\"");
    }
    double alter = 0;
    if (pugi::xml_node a = pitch.child("alter")) {
      const auto v = NumberOf(TextOf(a));
      if (!v) throw Error(ctx_.At(a), "<alter> \"" + TextOf(a) + "\" is not a number");
      if (std::fabs(*v) > 12) {
        throw Error(ctx_.At(a), "<alter> " + Shortened(TextOf(a)) +
                                    " is out of range (at most 12 semitones either way)");
      }
      alter = *v;
      if (std::fabs(alter - std::round(alter)) > kEps) {
        ctx_.Warn(a, "microtonal alter " + TextOf(a) + " rounded to the nearest key");
      }
    }
    const int semitone = kSemitone[std::toupper(static_cast<unsigned char>(step[0])) - 'A'];
    // Microtones round to the nearest key, a quarter tone toward the natural note (as
    // MuseScore plays ±0.5).
    const double rounded = alter >= 0 ? std::ceil(alter - 0.5) : std::floor(alter + 0.5);
    return (static_cast<int>(*octave) + 1) * 12 + semitone + static_cast<int>(rounded) + transpose_;
  }

  // The first playable fingering is the finger that presses the key; substitutions and
  // alternates after it are the finger that takes over or an editor's option.
  void ReadFingering(pugi::xml_node technical, pugi::xml_node note, WrittenNote* n) {
    std::vector<std::pair<double, int>> stacked;  // (default-y, finger)
    bool all_placed = true;
    for (pugi::xml_node f : technical.children("fingering")) {
      if (std::string(f.attribute("substitution").value()) == "yes") continue;
      if (std::string(f.attribute("alternate").value()) == "yes") continue;
      const std::string text = TextOf(f);
      const std::optional<int> finger = ParseFinger(text);
      if (!finger) {
        ctx_.Warn(note, "fingering \"" + text + "\" of the note of pitch " +
                            std::to_string(n->pitch) + " is not a finger 1-5; dropped");
        continue;
      }
      if (!n->finger) n->finger = finger;
      all_placed = all_placed && static_cast<bool>(f.attribute("default-y"));
      stacked.push_back({f.attribute("default-y").as_double(), *finger});
    }
    // Stacked fingerings of a chord written on one of its notes read bottom to top.
    if (all_placed) {
      std::stable_sort(stacked.begin(), stacked.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    if (stacked.size() >= 2) {
      n->stacked_fingers.clear();
      for (const auto& [y, finger] : stacked)
        n->stacked_fingers.push_back(finger);
    }
  }

  // A chord whose fingerings all sit on one of its notes (Finale and Sibelius write them so),
  // one per chord note, gives them to the notes from the lowest pitch up.
  static void SpreadChordFingerings(WrittenMeasure* m) {
    std::map<int, std::vector<std::size_t>> chords;
    for (std::size_t i = 0; i < m->notes.size(); ++i)
      chords[m->notes[i].chord].push_back(i);
    for (auto& [chord, members] : chords) {
      (void)chord;
      if (members.size() < 2) continue;
      int holders = 0, fingered = 0;
      std::size_t holder = 0;
      for (std::size_t i : members) {
        fingered += m->notes[i].finger.has_value();
        if (!m->notes[i].stacked_fingers.empty()) {
          ++holders;
          holder = i;
        }
      }
      if (holders != 1 || fingered != 1) continue;
      const std::vector<int> fingers = m->notes[holder].stacked_fingers;
      if (fingers.size() != members.size()) continue;
      std::stable_sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
        return m->notes[a].pitch < m->notes[b].pitch;
      });
      for (std::size_t k = 0; k < members.size(); ++k)
        m->notes[members[k]].finger = fingers[k];
    }
  }

  void ReadMeasure(const MeasureNodes& nodes) {
    WrittenMeasure m;
    m.number = nodes.measure.attribute("number").value();
    m.where = ctx_.At(nodes.measure);
    m.flow.where = m.where;
    time_ = 0;
    max_time_ = 0;
    last_onset_ = 0;
    chord_count_ = -1;
    pending_graces_.clear();
    last_chord_.clear();
    for (pugi::xml_node c : nodes.content.children()) {
      const char* name = c.name();
      if (std::strcmp(name, "note") == 0) {
        ReadNote(c, &m);
      } else if (std::strcmp(name, "backup") == 0) {
        time_ -= Quarters(c, c.child("duration"));
        if (time_ < -kEps) {
          ctx_.Warn(c, "<backup> goes before the start of the measure; clamped");
        }
        time_ = std::max(0.0, time_);
      } else if (std::strcmp(name, "forward") == 0) {
        Advance(Quarters(c, c.child("duration")), c);
      } else if (std::strcmp(name, "attributes") == 0) {
        ReadAttributes(c);
      } else if (std::strcmp(name, "direction") == 0) {
        ReadDirection(c, &m);
      } else if (std::strcmp(name, "sound") == 0) {
        ReadSound(c, &m);
      } else if (std::strcmp(name, "barline") == 0) {
        ReadBarline(c, &m);
      }
    }
    if (options_.spread_chord_fingerings) SpreadChordFingerings(&m);
    // Grace notes left at the end of a voice follow the chord before them.
    for (auto& [key, pending] : pending_graces_) {
      for (std::size_t i : pending) {
        m.notes[i].principal = last_chord_.count(key) ? last_chord_[key] : -1;
        m.notes[i].after_grace = m.notes[i].principal >= 0;
      }
    }
    m.length_q = max_time_;
    m.time_signature_q = time_signature_q_;
    // A direction's offset keeps its sound within the measure (MusicXML: "the current musical
    // location is always within the current measure").
    const double end = max_time_ > kEps ? max_time_ : time_signature_q_;
    for (auto* marks : {&m.tempos, &m.velocities}) {
      for (WrittenMark& mark : *marks)
        mark.onset_q = std::min(mark.onset_q, end);
    }
    part_.measures.push_back(std::move(m));
  }

  const DocContext& ctx_;
  const PartOptions options_;
  bool warned_divisions_ = false;
  WrittenPart part_;
  std::optional<double> divisions_;
  double time_signature_q_ = 0;
  bool saw_clef_ = false;
  int transpose_ = 0;  // semitones from written to sounding pitch
  // Within the current measure:
  double time_ = 0;
  double max_time_ = 0;
  double last_onset_ = 0;
  int chord_count_ = -1;
  std::map<int, std::vector<std::size_t>> pending_graces_;  // by voice
  std::map<int, int> last_chord_;                           // by voice
};

}  // namespace

SourceLocation DocContext::At(pugi::xml_node node) const {
  SourceLocation where{name};
  if (lines != nullptr && node) {
    lines->Locate(node.offset_debug(), &where.line, &where.column);
    // offset_debug points at the element name; its '<' is one column before.
    if (node.type() == pugi::node_element && where.column > 1) --where.column;
  }
  return where;
}

void DocContext::Warn(pugi::xml_node node, const std::string& message) const {
  if (warnings != nullptr) warnings->push_back({At(node), message});
}

WrittenPart ReadPart(const Part& info, const std::vector<MeasureNodes>& measures,
                     const DocContext& ctx, const PartOptions& options) {
  return PartReader(info, ctx, options).Read(measures);
}

}  // namespace ph::scores
