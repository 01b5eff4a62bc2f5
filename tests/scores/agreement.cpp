// Note-for-note comparison of a Performance with MuseScore 3's MIDI export of the same score.
#include "tests/scores/agreement.h"

#include <unistd.h>
#include <zip.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <pugixml.hpp>
#include <sstream>

#include "core/error.h"

namespace ph::testing {
namespace {

// Reads one entry of an open archive, or returns false.
bool ReadEntry(zip_t* archive, const char* entry, std::string& out) {
  zip_stat_t st;
  if (zip_stat(archive, entry, 0, &st) != 0 || !(st.valid & ZIP_STAT_SIZE)) return false;
  if (st.size > (256u << 20)) return false;
  std::unique_ptr<zip_file_t, int (*)(zip_file_t*)> file(zip_fopen(archive, entry, 0), zip_fclose);
  if (!file) return false;
  out.resize(st.size);
  return zip_fread(file.get(), out.data(), st.size) == static_cast<zip_int64_t>(st.size);
}

// The element children of <notations> that MuseScore 3 plays differently from the rhythm.
unsigned NotationMarks(const pugi::xml_node& notations) {
  unsigned marks = 0;
  for (const pugi::xml_node& child : notations.children()) {
    const std::string_view name = child.name();
    if (name == "ornaments" && child.first_child()) marks |= kMarkOrnament;
    if (name == "arpeggiate") marks |= kMarkArpeggio;
    if (name == "glissando" || name == "slide") marks |= kMarkGlissando;
    if (name == "fermata") marks |= kMarkFermata;
    if (name == "articulations") {
      for (const pugi::xml_node& a : child.children()) {
        const std::string_view art = a.name();
        if (art == "staccato" || art == "staccatissimo" || art == "spiccato" ||
            art == "detached-legato") {
          marks |= kMarkShortened;
        }
      }
    }
  }
  return marks;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Describe(const scores::Note& n) {
  char buf[200];
  std::snprintf(
      buf, sizeof buf, "m%s pitch %d at %.4f-%.4f s (line %d)",
      n.measure_number.empty() ? std::to_string(n.measure + 1).c_str() : n.measure_number.c_str(),
      n.pitch, n.onset_s, n.release_s, n.where.line);
  return buf;
}

}  // namespace

std::uint64_t HashBytes(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::string RootDocument(std::string_view bytes, const std::string& name) {
  if (bytes.substr(0, 2) != "PK") return std::string(bytes);
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &error);
  zip_t* archive = source ? zip_open_from_source(source, ZIP_RDONLY, &error) : nullptr;
  zip_error_fini(&error);
  if (!archive) {
    if (source) zip_source_free(source);
    throw Error(name + ": not a readable .mxl archive");
  }
  std::unique_ptr<zip_t, int (*)(zip_t*)> owner(archive, zip_close);
  // META-INF/container.xml names the root file; without it, the first .xml outside META-INF.
  std::string text;
  std::string root;
  if (ReadEntry(archive, "META-INF/container.xml", text)) {
    pugi::xml_document container;
    if (container.load_buffer(text.data(), text.size())) {
      root = container.select_node("//rootfile").node().attribute("full-path").value();
    }
  }
  if (root.empty()) {
    for (zip_int64_t i = 0; i < zip_get_num_entries(archive, 0); ++i) {
      const std::string entry = zip_get_name(archive, i, 0);
      if (entry.rfind("META-INF", 0) != 0 &&
          (entry.ends_with(".xml") || entry.ends_with(".musicxml"))) {
        root = entry;
        break;
      }
    }
  }
  if (root.empty() || !ReadEntry(archive, root.c_str(), text)) {
    throw Error(name + ": .mxl archive without a readable root file");
  }
  return text;
}

ScoreMarks ReadScoreMarks(std::string_view document, const std::string& name) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(document.data(), document.size());
  if (!parsed) throw Error(name + ": " + parsed.description());
  // Line starts, to turn pugixml's byte offsets into the 1-based lines the reader reports.
  std::vector<std::size_t> line_starts{0};
  for (std::size_t i = 0; i < document.size(); ++i) {
    if (document[i] == '\n') line_starts.push_back(i + 1);
  }
  const auto line_of = [&](const pugi::xml_node& node) {
    const auto offset = static_cast<std::size_t>(node.offset_debug());
    return static_cast<int>(std::upper_bound(line_starts.begin(), line_starts.end(), offset) -
                            line_starts.begin());
  };
  ScoreMarks marks;
  // MuseScore ornaments, rolls and articulations belong to a whole chord: a mark on one note
  // of a chord applies to all of them.
  constexpr unsigned kChordWide = kMarkOrnament | kMarkArpeggio | kMarkShortened;
  std::vector<int> chord_lines;
  unsigned chord_marks = 0;
  const auto end_chord = [&] {
    for (int line : chord_lines)
      marks[line] |= chord_marks & kChordWide;
    chord_lines.clear();
    chord_marks = 0;
  };
  pugi::xml_node chord_head;                  // the last <note> without <chord/>
  std::map<std::string, bool> grace_pending;  // per voice: graces wait for their principal
  bool in_principal = false;                  // chord members follow a principal
  pugi::xml_node measure;
  for (const pugi::xpath_node& x : doc.select_nodes("//note")) {
    const pugi::xml_node note = x.node();
    if (note.parent() != measure) {
      measure = note.parent();
      grace_pending.clear();
    }
    unsigned m = 0;
    const std::string voice = note.child_value("voice");
    if (note.child("grace")) {
      m |= kMarkGrace;
      grace_pending[voice] = true;
    } else if (note.child("chord")) {
      if (in_principal) m |= kMarkGracePrincipal;
    } else {
      in_principal = grace_pending[voice];
      grace_pending[voice] = false;
      if (in_principal) m |= kMarkGracePrincipal;
    }
    for (const pugi::xml_node& n : note.children("notations"))
      m |= NotationMarks(n);
    if (!note.child("chord")) {
      end_chord();
      chord_head = note;
    } else if (chord_head && chord_head.parent() == note.parent() &&
               std::string_view(chord_head.child_value("duration")) !=
                   std::string_view(note.child_value("duration"))) {
      m |= kMarkUnevenChord;
      marks[line_of(chord_head)] |= kMarkUnevenChord;
    }
    marks[line_of(note)] |= m;
    chord_lines.push_back(line_of(note));
    chord_marks |= m;
  }
  end_chord();
  return marks;
}

std::string Agreement::ToString() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "onsets %d/%d (%.1f%%), releases %d/%d (%.1f%%); of %d notes excluded %d grace "
                "(%d at MuseScore's onset), %d ornament, %d same-key; MuseScore %d notes, %d "
                "unmatched; offset %.1f ms",
                onset_matched, compared, 100 * OnsetFraction(), release_matched, release_compared,
                100 * ReleaseFraction(), ours, excluded_grace, grace_matched, excluded_ornament,
                excluded_same_key, theirs, theirs_unmatched, 1e3 * offset_s);
  return buf;
}

Agreement Compare(const scores::Performance& ours, const MidiFile& theirs, const ScoreMarks& marks,
                  const AgreementOptions& options) {
  const std::vector<scores::Note>& notes = ours.notes;
  const std::size_t n = notes.size();
  Agreement a;
  a.ours = static_cast<int>(n);
  a.theirs = static_cast<int>(theirs.notes.size());

  // Classify our notes from the score's marks.
  std::vector<Exclusion> exclusion(n, Exclusion::kNone);
  std::vector<bool> skip_release(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = marks.find(notes[i].where.line);
    const unsigned m = it == marks.end() ? 0u : it->second;
    if (notes[i].grace || (m & kMarkGrace)) {
      exclusion[i] = Exclusion::kGrace;
    } else if (m & kMarkGracePrincipal) {
      exclusion[i] = Exclusion::kGracePrincipal;
    } else if (m & (kMarkOrnament | kMarkArpeggio | kMarkGlissando)) {
      exclusion[i] = Exclusion::kOrnament;
    }
    if (m & (kMarkShortened | kMarkUnevenChord)) skip_release[i] = true;
  }
  // Notes of one pitch whose notated extents overlap, found per pitch in onset order. The
  // notated extent, because the reader already cuts a held key where it is struck again.
  {
    const auto notated_end = [&](std::size_t k) {
      return notes[k].onset_quarters + notes[k].duration_quarters;
    };
    std::map<int, std::vector<std::size_t>> sounding;  // per pitch, notes not yet ended
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::size_t>& active = sounding[notes[i].pitch];
      std::erase_if(
          active, [&](std::size_t k) { return notated_end(k) <= notes[i].onset_quarters + 1e-9; });
      if (!active.empty()) {
        for (std::size_t k : active) {
          if (exclusion[k] == Exclusion::kNone) exclusion[k] = Exclusion::kSameKey;
        }
        if (exclusion[i] == Exclusion::kNone) exclusion[i] = Exclusion::kSameKey;
      }
      active.push_back(i);
    }
  }
  // A grace delays the next note (or chord) of its voice, and an after-grace shortens the one
  // before it: both readers do so, by different amounts.
  const auto same_voice = [&](std::size_t i, std::size_t j) {
    return notes[i].part == notes[j].part && notes[i].staff == notes[j].staff &&
           notes[i].voice == notes[j].voice;
  };
  for (std::size_t g = 0; g < n; ++g) {
    if (exclusion[g] != Exclusion::kGrace) continue;
    double next_q = INFINITY;
    std::size_t before = n;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == g || exclusion[j] == Exclusion::kGrace || !same_voice(g, j)) continue;
      const double q = notes[j].onset_quarters;
      if (q >= notes[g].onset_quarters - 1e-9) next_q = std::min(next_q, q);
      if (q < notes[g].onset_quarters - 1e-9 && (before == n || q > notes[before].onset_quarters)) {
        before = j;
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (exclusion[j] == Exclusion::kNone && same_voice(g, j) &&
          std::abs(notes[j].onset_quarters - next_q) < 1e-9) {
        exclusion[j] = Exclusion::kGracePrincipal;
      }
    }
    if (before < n) skip_release[before] = true;
  }

  // Align the first onsets: MuseScore starts its MIDI at the first tick of the score.
  if (!notes.empty() && !theirs.notes.empty()) {
    a.offset_s = theirs.notes.front().onset_s - notes.front().onset_s;
  }

  // Their notes by pitch, in onset order.
  std::map<int, std::vector<std::size_t>> by_pitch;
  for (std::size_t j = 0; j < theirs.notes.size(); ++j)
    by_pitch[theirs.notes[j].pitch].push_back(j);
  std::vector<bool> used(theirs.notes.size(), false);
  const auto their_onset = [&](std::size_t j) { return theirs.notes[j].onset_s - a.offset_s; };
  // The unused note of `pitch` nearest to `t`, within `window`; theirs.notes.size() if none.
  // Of notes at the same onset (a unison MuseScore plays on two channels), the one whose
  // release is nearest `release`.
  const auto nearest = [&](int pitch, double t, double window, double release) {
    std::size_t best = theirs.notes.size();
    const auto it = by_pitch.find(pitch);
    if (it == by_pitch.end()) return best;
    const std::vector<std::size_t>& list = it->second;
    auto k = std::lower_bound(list.begin(), list.end(), t - window,
                              [&](std::size_t j, double v) { return their_onset(j) < v; });
    double best_d = window;
    double best_r = INFINITY;
    for (; k != list.end() && their_onset(*k) <= t + window; ++k) {
      const double d = std::abs(their_onset(*k) - t);
      if (used[*k] || d > window) continue;
      const double r = std::abs(theirs.notes[*k].release_s - a.offset_s - release);
      if (d < best_d - 1e-4 || (d <= best_d + 1e-4 && r < best_r)) {
        best = *k;
        best_d = std::min(d, best_d);
        best_r = r;
      }
    }
    return best;
  };
  const auto note_mismatch = [&](const std::string& text) {
    if (static_cast<int>(a.mismatches.size()) < options.max_listed) a.mismatches.push_back(text);
  };

  // Compared notes first, within the strict tolerance.
  for (std::size_t i = 0; i < n; ++i) {
    if (exclusion[i] == Exclusion::kGrace || exclusion[i] == Exclusion::kGracePrincipal) {
      ++a.excluded_grace;
      continue;
    }
    if (exclusion[i] == Exclusion::kOrnament) {
      ++a.excluded_ornament;
      continue;
    }
    if (exclusion[i] == Exclusion::kSameKey) {
      ++a.excluded_same_key;
      continue;
    }
    ++a.compared;
    const scores::Note& note = notes[i];
    const std::size_t j =
        nearest(note.pitch, note.onset_s, options.onset_tolerance_s, note.release_s);
    if (j == theirs.notes.size()) {
      const std::size_t near = nearest(note.pitch, note.onset_s, 1e9, note.release_s);
      char buf[120] = "no MuseScore note of that pitch";
      if (near < theirs.notes.size()) {
        std::snprintf(buf, sizeof buf, "nearest MuseScore onset of that pitch %+.1f ms",
                      1e3 * (their_onset(near) - note.onset_s));
      }
      note_mismatch("onset: " + Describe(note) + ": " + buf);
      continue;
    }
    used[j] = true;
    ++a.onset_matched;
    if (skip_release[i]) continue;
    ++a.release_compared;
    const double their_release = theirs.notes[j].release_s - a.offset_s;
    const double length = note.release_s - note.onset_s;
    if (std::abs(their_release - note.release_s) <= options.release_fraction * length) {
      ++a.release_matched;
    } else {
      char buf[120];
      std::snprintf(buf, sizeof buf, "MuseScore releases at %.4f s (%+.0f%% of the length)",
                    their_release, 100 * (their_release - note.release_s) / length);
      note_mismatch("release: " + Describe(note) + ": " + buf);
    }
  }
  // Then the excluded ones, loosely, so that their MuseScore notes are not counted as extra.
  for (std::size_t i = 0; i < n; ++i) {
    if (exclusion[i] == Exclusion::kNone) continue;
    const bool grace =
        exclusion[i] == Exclusion::kGrace || exclusion[i] == Exclusion::kGracePrincipal;
    std::size_t j =
        nearest(notes[i].pitch, notes[i].onset_s, options.onset_tolerance_s, notes[i].release_s);
    if (grace && j < theirs.notes.size()) ++a.grace_matched;
    if (j == theirs.notes.size()) {
      j = nearest(notes[i].pitch, notes[i].onset_s, options.excluded_window_s, notes[i].release_s);
    }
    if (j < theirs.notes.size()) used[j] = true;
  }
  a.theirs_unmatched = static_cast<int>(std::count(used.begin(), used.end(), false));
  return a;
}

bool HaveMuseScore() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path exe = std::filesystem::path(dir) / "mscore3";
    if (::access(exe.c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::filesystem::path MuseScoreMidi(const std::filesystem::path& score,
                                    const std::filesystem::path& cache_dir) {
  char key[32];
  std::snprintf(key, sizeof key, "%016llx",
                static_cast<unsigned long long>(HashBytes(Slurp(score))));
  const std::filesystem::path out = cache_dir / (std::string(key) + ".mid");
  std::error_code ec;
  if (std::filesystem::file_size(out, ec) > 0 && !ec) return out;
  std::filesystem::create_directories(cache_dir);
  // A private temporary name, renamed when complete: parallel tests never see half a file.
  const std::string tmp_stem = std::string(key) + "." + std::to_string(::getpid());
  const std::filesystem::path tmp = cache_dir / (tmp_stem + ".tmp.mid");
  const std::filesystem::path log = cache_dir / (tmp_stem + ".log");
  const std::string command = "QT_QPA_PLATFORM=offscreen timeout 300 mscore3 -o " +
                              Quote(tmp.string()) + " " + Quote(score.string()) + " > " +
                              Quote(log.string()) + " 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0 || std::filesystem::file_size(tmp, ec) == 0 || ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(score.string() + ": mscore3 could not export MIDI (status " +
                std::to_string(status) + "); see " + log.string());
  }
  std::filesystem::rename(tmp, out);
  std::filesystem::remove(log, ec);
  return out;
}

}  // namespace ph::testing
