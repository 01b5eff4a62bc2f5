// From written measures to key presses in seconds (see performance_builder.h).
#include "scores/performance_builder.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "core/check.h"
#include "core/error.h"
#include "scores/repeat_unfolder.h"

namespace ph::scores {
namespace {

constexpr double kTimeEps = 1e-7;  // quarter notes; positions closer than this are the same
// No performance holds more key presses than this (hours of the densest piano music).
constexpr std::size_t kMaxPerformedNotes = 2'000'000;

// Quarter-note position to seconds through a tempo map.
class TempoMap {
 public:
  TempoMap(std::vector<TempoChange> changes) : changes_(std::move(changes)) {}
  double Seconds(double q) const {
    auto it = std::upper_bound(changes_.begin(), changes_.end(), q,
                               [](double x, const TempoChange& t) { return x < t.onset_quarters; });
    if (it != changes_.begin()) --it;
    return it->onset_s + (q - it->onset_quarters) * 60.0 / it->bpm;
  }
  const std::vector<TempoChange>& changes() const { return changes_; }

 private:
  std::vector<TempoChange> changes_;
};

struct Mark {
  double q;
  int part;
  double value;
};

TempoMap BuildTempoMap(std::vector<Mark> tempos, double default_bpm) {
  std::stable_sort(tempos.begin(), tempos.end(), [](const Mark& a, const Mark& b) {
    return a.q < b.q - kTimeEps || (std::fabs(a.q - b.q) <= kTimeEps && a.part < b.part);
  });
  std::vector<TempoChange> map{{0, 0, default_bpm}};
  for (const Mark& t : tempos) {
    // At one position the last mark (last part, last in the document) wins, as in MuseScore.
    TempoChange& last = map.back();
    if (std::fabs(t.q - last.onset_quarters) <= kTimeEps) {
      last.bpm = t.value;
      continue;
    }
    if (t.value == last.bpm) continue;
    const double s = last.onset_s + (t.q - last.onset_quarters) * 60.0 / last.bpm;
    map.push_back({s, t.q, t.value});
  }
  // A mark at the very start may have made the first two entries equal.
  std::vector<TempoChange> merged;
  for (const TempoChange& c : map) {
    if (!merged.empty() && merged.back().bpm == c.bpm) continue;
    merged.push_back(c);
  }
  return TempoMap(std::move(merged));
}

// A note as performed, before it becomes a Note.
struct Played {
  const WrittenNote* w = nullptr;
  int part = 0;
  int k = 0;  // performed measure index
  double on_q = 0;
  double end_q = 0;  // after ties are merged
  double duration_q = 0;
  double onset_s = 0, release_s = 0, own_release_s = 0;
  int velocity = 80;
  bool merged_away = false;
};

class Builder {
 public:
  Builder(const std::vector<WrittenPart>& parts, const ReadOptions& options, Performance* out)
      : parts_(parts), options_(options), out_(out) {}

  void Build() {
    PH_CHECK_MSG(options_.default_tempo_bpm > 0 && std::isfinite(options_.default_tempo_bpm),
                 "ReadOptions::default_tempo_bpm must be positive");
    const std::vector<MeasureFlow> flow = Flow();
    order_ = options_.unfold_repeats ? UnfoldMeasures(flow, &out_->warnings)
                                     : MeasuresAsWritten(static_cast<int>(flow.size()));
    LayMeasures();
    CollectNotes();
    MergeTies();
    const TempoMap tempo = CollectTempos();
    for (Played& p : played_) {
      p.onset_s = tempo.Seconds(p.on_q);
      p.release_s = tempo.Seconds(p.end_q);
      p.own_release_s = tempo.Seconds(p.on_q + p.w->duration_q);
    }
    TimeGraceNotes(tempo);
    Emit(tempo);
  }

 private:
  std::vector<MeasureFlow> Flow() {
    std::vector<MeasureFlow> flow;
    for (const WrittenMeasure& m : parts_[0].measures)
      flow.push_back(m.flow);
    for (std::size_t p = 1; p < parts_.size(); ++p) {
      if (parts_[p].measures.size() != flow.size()) {
        out_->warnings.push_back(
            {parts_[p].measures.empty() ? SourceLocation{} : parts_[p].measures[0].where,
             "part " + parts_[p].info.id + " has " + std::to_string(parts_[p].measures.size()) +
                 " measures, the first part " + std::to_string(flow.size()) +
                 "; the first part's measures set the order"});
      }
    }
    return flow;
  }

  // Each measure lasts as long as the furthest point any part reaches in it.
  void LayMeasures() {
    const std::size_t n = parts_[0].measures.size();
    std::vector<double> length(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      double ts = 0;
      for (const WrittenPart& part : parts_) {
        if (i >= part.measures.size()) continue;
        length[i] = std::max(length[i], part.measures[i].length_q);
        ts = std::max(ts, part.measures[i].time_signature_q);
      }
      // A measure with nothing in it at all still takes its time signature's length.
      if (length[i] <= kTimeEps) length[i] = ts;
    }
    start_q_.resize(order_.size() + 1, 0);
    for (std::size_t k = 0; k < order_.size(); ++k)
      start_q_[k + 1] = start_q_[k] + length[order_[k]];
  }

  void CollectNotes() {
    // Unfolding multiplies the notes; refuse before allocating a pathological amount.
    std::size_t total = 0;
    for (const WrittenPart& part : parts_) {
      for (int i : order_) {
        if (static_cast<std::size_t>(i) < part.measures.size())
          total += part.measures[static_cast<std::size_t>(i)].notes.size();
      }
    }
    if (total > kMaxPerformedNotes) {
      throw Error(parts_[0].measures.empty() ? SourceLocation{} : parts_[0].measures[0].where,
                  "the score unfolds to " + std::to_string(total) + " notes, more than " +
                      std::to_string(kMaxPerformedNotes) + "; check its repeats");
    }
    played_.reserve(total);
    for (std::size_t p = 0; p < parts_.size(); ++p) {
      std::vector<std::pair<double, double>> velocities;  // (q, velocity)
      for (std::size_t k = 0; k < order_.size(); ++k) {
        const std::size_t i = static_cast<std::size_t>(order_[k]);
        if (i >= parts_[p].measures.size()) continue;
        for (const WrittenMark& v : parts_[p].measures[i].velocities)
          velocities.push_back({start_q_[k] + v.onset_q, v.value});
      }
      std::stable_sort(velocities.begin(), velocities.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t k = 0; k < order_.size(); ++k) {
        const std::size_t i = static_cast<std::size_t>(order_[k]);
        if (i >= parts_[p].measures.size()) continue;
        for (const WrittenNote& w : parts_[p].measures[i].notes) {
          Played pl;
          pl.w = &w;
          pl.part = static_cast<int>(p);
          pl.k = static_cast<int>(k);
          pl.on_q = start_q_[k] + w.onset_q;
          pl.end_q = pl.on_q + w.duration_q;
          pl.duration_q = w.duration_q;
          pl.velocity = options_.default_velocity;
          auto it = std::upper_bound(velocities.begin(), velocities.end(), pl.on_q + kTimeEps,
                                     [](double q, const auto& v) { return q < v.first; });
          if (it != velocities.begin()) pl.velocity = static_cast<int>((it - 1)->second);
          if (w.velocity) pl.velocity = *w.velocity;
          pl.velocity = std::clamp(pl.velocity, 1, 127);
          played_.push_back(pl);
        }
      }
    }
  }

  // A tie stop continues the open tie of the same pitch in the same part that ends where it
  // starts, preferring the same staff and voice.
  void MergeTies() {
    std::vector<std::size_t> idx(played_.size());
    for (std::size_t i = 0; i < idx.size(); ++i)
      idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return std::tie(played_[a].part, played_[a].on_q) <
             std::tie(played_[b].part, played_[b].on_q);
    });
    std::vector<std::size_t> open, unterminated;
    std::set<std::string> warned_stop;
    for (std::size_t i : idx) {
      Played& n = played_[i];
      if (n.w->grace) continue;
      // A tie stop continues the open tie of its pitch that ends where it starts, else one
      // that ended earlier (ties into a later chord: the key is held); same voice and staff
      // are preferred.
      int best = -1;
      int best_score = -1;
      for (std::size_t j = 0; j < open.size(); ++j) {
        const Played& o = played_[open[j]];
        if (o.part != n.part || o.w->pitch != n.w->pitch || o.end_q > n.on_q + 1e-6) continue;
        const bool exact = std::fabs(o.end_q - n.on_q) <= 1e-6;
        const int score = 4 * exact + (o.w->staff == n.w->staff) + (o.w->voice == n.w->voice);
        if (score > best_score) {
          best = static_cast<int>(j);
          best_score = score;
        }
      }
      // Without its stop, a tie still reaches the next note of its pitch in its voice and
      // staff that starts where it ends (MuseScore ties it too; exporters drop stops).
      const bool missing_stop = !n.w->tie_stop && best_score == 6;
      if (best >= 0 && (n.w->tie_stop || missing_stop)) {
        Played& o = played_[open[static_cast<std::size_t>(best)]];
        if (missing_stop && warned_stop.insert(n.w->where.ToString()).second) {
          out_->warnings.push_back(
              {n.w->where,
               "this note has no <tie type=\"stop\"/> but continues the tie before it "
               "(pitch " +
                   std::to_string(n.w->pitch) + "); tied"});
        }
        o.end_q = std::max(o.end_q, n.on_q + n.duration_q);
        o.duration_q += n.duration_q;
        n.merged_away = true;
        if (!n.w->tie_start) open.erase(open.begin() + best);
        continue;
      }
      // The key is struck again: earlier ties of this pitch can no longer continue.
      std::erase_if(open, [&](std::size_t j) {
        const Played& o = played_[j];
        const bool dead = o.part == n.part && o.w->pitch == n.w->pitch && o.end_q < n.on_q - 1e-6;
        if (dead) unterminated.push_back(j);
        return dead;
      });
      if (n.w->tie_start) open.push_back(i);
    }
    unterminated.insert(unterminated.end(), open.begin(), open.end());
    std::set<std::string> warned;
    for (std::size_t j : unterminated) {
      const Played& o = played_[j];
      if (!warned.insert(o.w->where.ToString()).second) continue;
      out_->warnings.push_back({o.w->where, "the tie from this note (pitch " +
                                                std::to_string(o.w->pitch) +
                                                ") never stops; the note ends at its own end"});
    }
  }

  // After a jump back (repeat, D.C., D.S.) the tempo is the last one played unless the
  // target measure has a mark on its first beat, as in MuseScore 3's MIDI export: it replays
  // only the tempo changes inside each unfolded stretch, and the start of the piece always
  // holds one (default_tempo_bpm when nothing is written there).
  TempoMap CollectTempos() {
    std::vector<Mark> tempos;
    for (std::size_t k = 1; k < order_.size(); ++k) {
      // Part -1 sorts first: a mark written there overrides it.
      if (order_[k] == 0) tempos.push_back({start_q_[k], -1, options_.default_tempo_bpm});
    }
    for (std::size_t p = 0; p < parts_.size(); ++p) {
      for (std::size_t k = 0; k < order_.size(); ++k) {
        const std::size_t i = static_cast<std::size_t>(order_[k]);
        if (i >= parts_[p].measures.size()) continue;
        for (const WrittenMark& t : parts_[p].measures[i].tempos)
          tempos.push_back({start_q_[k] + t.onset_q, static_cast<int>(p), t.value});
      }
    }
    return BuildTempoMap(std::move(tempos), options_.default_tempo_bpm);
  }

  // Grace notes as MuseScore 3 plays them (see ReadOptions::grace_duration_s): before a chord
  // they sound from its beat and delay it; after it they take the end of it.
  void TimeGraceNotes(const TempoMap& tempo) {
    using Key = std::tuple<int, int, int>;                   // part, performed measure, chord
    using Graces = std::map<int, std::vector<std::size_t>>;  // grace chord → its notes
    std::map<Key, std::vector<std::size_t>> chords;
    std::map<Key, std::pair<Graces, Graces>> graces;  // before, after
    for (std::size_t i = 0; i < played_.size(); ++i) {
      const Played& p = played_[i];
      if (p.merged_away) continue;
      if (!p.w->grace) {
        chords[{p.part, p.k, p.w->chord}].push_back(i);
      } else if (p.w->principal >= 0) {
        auto& g = graces[{p.part, p.k, p.w->principal}];
        (p.w->after_grace ? g.second : g.first)[p.w->chord].push_back(i);
      }
    }
    std::set<std::size_t> placed;
    const auto place = [&](const Graces& g, double start, double each) {
      int j = 0;
      for (const auto& [chord, notes] : g) {
        (void)chord;
        for (std::size_t i : notes) {
          played_[i].onset_s = start + j * each;
          played_[i].release_s = start + (j + 1) * each;
          placed.insert(i);
        }
        ++j;
      }
    };
    for (const auto& [key, g] : graces) {
      auto it = chords.find(key);
      if (it == chords.end()) continue;
      const Played& head = played_[it->second.front()];
      const double t0 = head.onset_s;
      const double t1 = head.own_release_s;
      const double length = t1 - t0;
      if (length <= 0) continue;
      const auto& [before, after] = g;
      const int nb = static_cast<int>(before.size());
      const int na = static_cast<int>(after.size());
      const int dots = head.w->dots;
      const double share = dots == 1 ? 2.0 / 3 : dots == 2 ? 4.0 / 7 : 0.5;
      double weight_after = static_cast<double>(na) / (nb + na);
      if (nb > 0) {
        const bool acciaccatura = played_[before.begin()->second.front()].w->acciaccatura;
        double total = length * share * nb / (nb + na);
        if (acciaccatura) {
          total = std::min(nb * options_.grace_duration_s, options_.grace_max_fraction * length);
          weight_after = 1;
        }
        place(before, t0, total / nb);
        for (std::size_t c : it->second)
          played_[c].onset_s = t0 + total;
      }
      if (na > 0) {
        const double total = length * share * weight_after;
        place(after, t1 - total, total / na);
        for (std::size_t c : it->second) {
          // A chord tied on past its own end keeps sounding under the grace notes.
          if (played_[c].release_s <= t1 + 1e-9) played_[c].release_s = t1 - total;
        }
      }
    }
    const double d_grace = options_.grace_duration_s;
    for (std::size_t i = 0; i < played_.size(); ++i) {
      Played& p = played_[i];
      if (p.merged_away) continue;
      if ((p.w->grace && !placed.count(i)) || p.release_s - p.onset_s < 1e-6) {
        p.onset_s = tempo.Seconds(p.on_q);
        p.release_s = p.onset_s + d_grace;
      }
    }
  }

  Hand HandOf(int part, int staff) const {
    Hand hand = Hand::kRight;
    const bool two_single_staff_parts =
        parts_.size() == 2 && parts_[0].info.staves == 1 && parts_[1].info.staves == 1;
    if (two_single_staff_parts) {
      hand = part == 0 ? Hand::kRight : Hand::kLeft;
    } else if (parts_[static_cast<std::size_t>(part)].info.staves >= 2) {
      hand = staff == 1 ? Hand::kRight : Hand::kLeft;
    } else {
      hand = parts_[static_cast<std::size_t>(part)].bass_clef ? Hand::kLeft : Hand::kRight;
    }
    using HA = ReadOptions::HandAssignment;
    switch (options_.hands) {
      case HA::kAuto:
        return hand;
      case HA::kAllRight:
        return Hand::kRight;
      case HA::kAllLeft:
        return Hand::kLeft;
      case HA::kSwapped:
        return hand == Hand::kRight ? Hand::kLeft : Hand::kRight;
    }
    return hand;
  }

  void Emit(const TempoMap& tempo) {
    for (const WrittenPart& p : parts_)
      out_->parts.push_back(p.info);
    out_->tempo_map = tempo.changes();
    double end_s = tempo.Seconds(start_q_.back());
    for (const Played& p : played_) {
      if (p.merged_away) continue;
      Note n;
      n.pitch = p.w->pitch;
      n.onset_s = p.onset_s;
      n.release_s = std::max(p.release_s, p.onset_s + 1e-6);
      n.onset_quarters = p.on_q;
      n.duration_quarters = p.duration_q;
      n.hand = HandOf(p.part, p.w->staff);
      n.finger = p.w->finger;
      n.velocity = p.velocity;
      n.measure = p.k;
      n.measure_number =
          parts_[static_cast<std::size_t>(p.part)]
              .measures[static_cast<std::size_t>(order_[static_cast<std::size_t>(p.k)])]
              .number;
      n.part = p.part;
      n.staff = p.w->staff;
      n.voice = p.w->voice;
      n.grace = p.w->grace;
      n.where = p.w->where;
      end_s = std::max(end_s, n.release_s);
      out_->notes.push_back(std::move(n));
    }
    std::stable_sort(out_->notes.begin(), out_->notes.end(), [](const Note& a, const Note& b) {
      return a.onset_s < b.onset_s || (a.onset_s == b.onset_s && a.pitch < b.pitch);
    });
    OneKeyOnePress();
    out_->duration_s = end_s;
  }

  // A key cannot be pressed twice at once: a unison of two voices (or parts) becomes one
  // press lasting as long as the longer, and a key struck again while held is released at
  // the new onset.
  void OneKeyOnePress() {
    constexpr double kSameTime = 1e-6;  // seconds
    std::vector<Note>& notes = out_->notes;
    std::map<int, std::size_t> last;  // pitch → index of its latest kept note
    std::vector<bool> drop(notes.size(), false);
    for (std::size_t i = 0; i < notes.size(); ++i) {
      Note& n = notes[i];
      auto it = last.find(n.pitch);
      if (it != last.end()) {
        Note& prev = notes[it->second];
        if (n.onset_s - prev.onset_s <= kSameTime) {
          prev.release_s = std::max(prev.release_s, n.release_s);
          prev.duration_quarters = std::max(prev.duration_quarters, n.duration_quarters);
          if (!prev.finger) prev.finger = n.finger;
          drop[i] = true;
          continue;
        }
        if (prev.release_s > n.onset_s) prev.release_s = n.onset_s;
      }
      last[n.pitch] = i;
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < notes.size(); ++i) {
      if (drop[i]) continue;
      if (kept != i) notes[kept] = std::move(notes[i]);
      ++kept;
    }
    notes.resize(kept);
  }

  const std::vector<WrittenPart>& parts_;
  const ReadOptions& options_;
  Performance* out_;
  std::vector<int> order_;
  std::vector<double> start_q_;
  std::vector<Played> played_;
};

}  // namespace

void BuildPerformance(const std::vector<WrittenPart>& parts, const ReadOptions& options,
                      Performance* out) {
  Builder(parts, options, out).Build();
}

}  // namespace ph::scores
