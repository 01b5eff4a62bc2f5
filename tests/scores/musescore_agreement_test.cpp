// Checks the score reader against independent readings: MuseScore 3's MIDI export of corpus
// pieces, the MIDI reader and matcher used for it, and a sweep of every corpus file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "scores/reader.h"
#include "tests/scores/agreement.h"
#include "tests/scores/midi_file.h"
#include "tests/test_util.h"

namespace ph::testing {
namespace {

namespace fs = std::filesystem;

std::string Bytes(std::initializer_list<int> values) {
  std::string s;
  for (int v : values)
    s += static_cast<char>(v);
  return s;
}

// A Standard MIDI File with these tracks (each without its MTrk header).
std::string Smf(int format, int ticks_per_quarter, const std::vector<std::string>& tracks) {
  std::string s = "MThd" + Bytes({0, 0, 0, 6, 0, format, 0, static_cast<int>(tracks.size()),
                                  ticks_per_quarter >> 8, ticks_per_quarter & 0xff});
  for (const std::string& t : tracks) {
    const auto n = static_cast<int>(t.size());
    s += "MTrk" + Bytes({n >> 24, (n >> 16) & 0xff, (n >> 8) & 0xff, n & 0xff}) + t;
  }
  return s;
}

TEST(MidiFile, Format0WithRunningStatusAndTempoChange) {
  // 96 ticks a quarter; 120 bpm, then 60 bpm from tick 96.
  const std::string track =
      Bytes({0x00, 0xff, 0x51, 0x03, 0x07, 0xa1, 0x20}) +  // tempo 500000 us
      Bytes({0x00, 0x90, 60, 100}) +                       // C4 on
      Bytes({0x00, 64, 90}) +                              // E4 on, running status
      Bytes({0x60, 60, 0}) +                               // tick 96: C4 off (velocity 0)
      Bytes({0x00, 64, 0}) +                               // E4 off
      Bytes({0x00, 0xff, 0x51, 0x03, 0x0f, 0x42, 0x40}) +  // tempo 1000000 us at tick 96
      Bytes({0x00, 0x90, 67, 80}) +                        // G4 on (meta cancelled running status)
      Bytes({0x60, 0x80, 67, 64}) +                        // tick 192: G4 off
      Bytes({0x00, 0x90, 72, 70}) +                        // C5 on
      Bytes({0x81, 0x48, 0x80, 72, 0}) +                   // 200 ticks later (two-byte VLQ): off
      Bytes({0x00, 0xff, 0x2f, 0x00});
  const MidiFile f = ReadMidiFile(Smf(0, 96, {track}), "test.mid");
  EXPECT_EQ(f.format, 0);
  EXPECT_EQ(f.ticks_per_quarter, 96);
  ASSERT_EQ(f.tempo_map.size(), 2u);
  EXPECT_DOUBLE_EQ(f.tempo_map[1].onset_s, 0.5);
  ASSERT_EQ(f.notes.size(), 4u);
  EXPECT_EQ(f.notes[0].pitch, 60);
  EXPECT_EQ(f.notes[0].velocity, 100);
  EXPECT_EQ(f.notes[1].pitch, 64);
  EXPECT_DOUBLE_EQ(f.notes[1].onset_s, 0.0);
  EXPECT_DOUBLE_EQ(f.notes[1].release_s, 0.5);
  EXPECT_EQ(f.notes[2].pitch, 67);
  EXPECT_DOUBLE_EQ(f.notes[2].onset_s, 0.5);
  EXPECT_DOUBLE_EQ(f.notes[2].release_s, 1.5);
  EXPECT_EQ(f.notes[3].pitch, 72);
  EXPECT_DOUBLE_EQ(f.notes[3].onset_s, 1.5);
  EXPECT_DOUBLE_EQ(f.notes[3].release_s, 1.5 + 200.0 / 96.0);
}

TEST(MidiFile, Format1TempoTrackAppliesToEveryTrack) {
  // 480 ticks a quarter; 100 bpm (600000 us), then 200 bpm (300000 us) from tick 480.
  const std::string tempo = Bytes({0x00, 0xff, 0x51, 0x03, 0x09, 0x27, 0xc0}) +
                            Bytes({0x83, 0x60, 0xff, 0x51, 0x03, 0x04, 0x93, 0xe0}) +
                            Bytes({0x00, 0xff, 0x2f, 0x00});
  const std::string right = Bytes({0x00, 0x90, 60, 90, 0x87, 0x40, 0x80, 60, 0}) +  // 0-960
                            Bytes({0x00, 0xff, 0x2f, 0x00});
  const std::string left = Bytes({0x81, 0x70, 0x91, 48, 90}) +  // tick 240, channel 1
                           Bytes({0x83, 0x60, 48, 0}) +         // tick 720: off by velocity 0
                           Bytes({0x00, 0xff, 0x2f, 0x00});
  const MidiFile f = ReadMidiFile(Smf(1, 480, {tempo, right, left}), "test.mid");
  EXPECT_EQ(f.format, 1);
  EXPECT_EQ(f.track_count, 3);
  ASSERT_EQ(f.notes.size(), 2u);
  EXPECT_EQ(f.notes[0].pitch, 60);
  EXPECT_EQ(f.notes[0].track, 1);
  EXPECT_DOUBLE_EQ(f.notes[0].onset_s, 0.0);
  EXPECT_NEAR(f.notes[0].release_s, 0.6 + 0.3, 1e-12);
  EXPECT_EQ(f.notes[1].pitch, 48);
  EXPECT_EQ(f.notes[1].channel, 1);
  EXPECT_EQ(f.notes[1].track, 2);
  EXPECT_NEAR(f.notes[1].onset_s, 0.3, 1e-12);
  EXPECT_NEAR(f.notes[1].release_s, 0.6 + 0.15, 1e-12);
}

TEST(MidiFile, OverlappingPressesOfOneKeyPairFirstInFirstOut) {
  const std::string track = Bytes({0x00, 0x90, 60, 90, 0x0a, 60, 91, 0x0a, 0x80, 60, 0}) +
                            Bytes({0x0a, 60, 0, 0x00, 0xff, 0x2f, 0x00});
  const MidiFile f = ReadMidiFile(Smf(0, 100, {track}), "test.mid");
  ASSERT_EQ(f.notes.size(), 2u);
  EXPECT_EQ(f.notes[0].onset_ticks, 0);
  EXPECT_EQ(f.notes[0].release_ticks, 20);
  EXPECT_EQ(f.notes[1].onset_ticks, 10);
  EXPECT_EQ(f.notes[1].release_ticks, 30);
}

TEST(MidiFile, MalformedInputThrowsPhError) {
  const std::string good = Smf(0, 96, {Bytes({0x00, 0x90, 60, 90, 0x60, 60, 0})});
  EXPECT_NO_THROW(ReadMidiFile(good, "good.mid"));
  EXPECT_THROW(ReadMidiFile(good.substr(0, good.size() - 2), "cut.mid"), Error);
  EXPECT_THROW(ReadMidiFile("RIFF" + good.substr(4), "riff.mid"), Error);
  EXPECT_THROW(ReadMidiFile(Smf(0, 96, {Bytes({0x00, 60, 90})}), "nostatus.mid"), Error);
  EXPECT_THROW(ReadMidiFile(Smf(0, 96, {Bytes({0xff, 0xff, 0xff, 0xff, 0x7f})}), "vlq.mid"), Error);
}

scores::Note MakeNote(int pitch, double onset_s, double release_s, int line) {
  scores::Note n;
  n.pitch = pitch;
  n.onset_s = onset_s;
  n.release_s = release_s;
  n.onset_quarters = onset_s * 2;  // 120 bpm
  n.duration_quarters = (release_s - onset_s) * 2;
  n.where.line = line;
  return n;
}

MidiNote MakeMidiNote(int pitch, double onset_s, double release_s) {
  MidiNote m;
  m.pitch = pitch;
  m.onset_s = onset_s;
  m.release_s = release_s;
  return m;
}

TEST(Agreement, CountsOnsetsWithinToleranceAfterAligningTheFirstNote) {
  scores::Performance ours;
  ours.notes = {MakeNote(60, 0.0, 0.5, 10), MakeNote(64, 0.5, 1.0, 20), MakeNote(67, 1.0, 1.5, 30),
                MakeNote(72, 1.5, 2.0, 40)};
  MidiFile theirs;  // one second of lead-in, 1 ms and 3 ms of jitter, one release 10% early
  theirs.notes = {MakeMidiNote(60, 1.0, 1.5), MakeMidiNote(64, 1.501, 2.0),
                  MakeMidiNote(67, 2.003, 2.5), MakeMidiNote(72, 2.5, 2.95),
                  MakeMidiNote(74, 2.5, 2.6)};
  const Agreement a = Compare(ours, theirs, {});
  EXPECT_DOUBLE_EQ(a.offset_s, 1.0);
  EXPECT_EQ(a.compared, 4);
  EXPECT_EQ(a.onset_matched, 3);
  EXPECT_EQ(a.release_compared, 3);
  EXPECT_EQ(a.release_matched, 2);
  EXPECT_EQ(a.theirs_unmatched, 2);  // G4, 3 ms late, and the D5 we do not have
  ASSERT_EQ(a.mismatches.size(), 2u);
  EXPECT_NE(a.mismatches[0].find("pitch 67"), std::string::npos) << a.mismatches[0];
  EXPECT_NE(a.mismatches[1].find("release"), std::string::npos) << a.mismatches[1];
}

TEST(Agreement, ExcludesGracesTheirPrincipalsAndOrnamentsAndShortReleases) {
  scores::Performance ours;
  ours.notes = {MakeNote(62, 0.0, 0.06, 1), MakeNote(60, 0.06, 0.5, 2), MakeNote(64, 0.5, 1.0, 3),
                MakeNote(67, 1.0, 1.5, 4)};
  ours.notes[0].grace = true;
  ours.notes[0].onset_quarters = ours.notes[1].onset_quarters = 0;
  MidiFile theirs;  // MuseScore plays the grace longer, trills the E4, and shortens the G4
  theirs.notes = {MakeMidiNote(62, 0.0, 0.12),  MakeMidiNote(60, 0.12, 0.5),
                  MakeMidiNote(64, 0.5, 0.56),  MakeMidiNote(65, 0.56, 0.62),
                  MakeMidiNote(64, 0.62, 0.68), MakeMidiNote(67, 1.0, 1.25)};
  const ScoreMarks marks = {{3, kMarkOrnament}, {4, kMarkShortened}};
  const Agreement a = Compare(ours, theirs, marks);
  EXPECT_EQ(a.excluded_grace, 2);
  EXPECT_EQ(a.excluded_ornament, 1);
  EXPECT_EQ(a.compared, 1);
  EXPECT_EQ(a.onset_matched, 1);
  EXPECT_EQ(a.release_compared, 0);
  EXPECT_EQ(a.theirs_unmatched, 2);  // the trill's two extra notes
}

TEST(Agreement, ExcludesOverlappingNotesOfOnePitch) {
  scores::Performance ours;  // a unison of two voices, and a third voice beside them
  ours.notes = {MakeNote(60, 0.0, 0.5, 1), MakeNote(60, 0.0, 1.0, 2), MakeNote(64, 0.25, 0.5, 3),
                MakeNote(60, 1.0, 1.5, 4)};
  MidiFile theirs;  // MuseScore plays the unison once
  theirs.notes = {MakeMidiNote(60, 0.0, 1.0), MakeMidiNote(64, 0.25, 0.5),
                  MakeMidiNote(60, 1.0, 1.5)};
  const Agreement a = Compare(ours, theirs, {});
  EXPECT_EQ(a.excluded_same_key, 2);
  EXPECT_EQ(a.compared, 2);  // the re-struck C4 at 1 s touches the unison but does not overlap
  EXPECT_EQ(a.onset_matched, 2);
  EXPECT_EQ(a.release_matched, 2);
  EXPECT_EQ(a.theirs_unmatched, 0);
}

TEST(Agreement, PrefersTheMuseScoreNoteWithTheNearestReleaseAmongEqualOnsets) {
  scores::Performance ours;  // a unison of two parts, read as one press (the longer)
  ours.notes = {MakeNote(60, 0.0, 1.0, 1)};
  MidiFile theirs;  // MuseScore plays it on both parts' channels
  theirs.notes = {MakeMidiNote(60, 0.0, 0.5), MakeMidiNote(60, 0.0, 1.0)};
  const Agreement a = Compare(ours, theirs, {});
  EXPECT_EQ(a.onset_matched, 1);
  EXPECT_EQ(a.release_matched, 1);
  EXPECT_EQ(a.theirs_unmatched, 1);
}

TEST(Agreement, ReadsMarksByLineFromTheDocument) {
  const std::string xml =
      "<score-partwise><part id='P1'><measure number='1'>\n"
      "<note><grace/><pitch><step>D</step><octave>4</octave></pitch></note>\n"
      "<note><pitch><step>C</step><octave>4</octave></pitch><duration>1</duration>\n"
      "  <notations><articulations><staccato/></articulations></notations></note>\n"
      "<note><pitch><step>E</step><octave>4</octave></pitch><duration>1</duration>"
      "<notations><ornaments><trill-mark/></ornaments><fermata/></notations></note>\n"
      "<note><pitch><step>G</step><octave>4</octave></pitch><duration>1</duration>"
      "<notations><arpeggiate/></notations></note>\n"
      "<note><pitch><step>A</step><octave>4</octave></pitch><duration>2</duration></note>\n"
      "<note><chord/><pitch><step>C</step><octave>5</octave></pitch><duration>1</duration>"
      "<notations><ornaments><tremolo>1</tremolo></ornaments></notations></note>\n"
      "</measure></part></score-partwise>\n";
  const ScoreMarks marks = ReadScoreMarks(RootDocument(xml, "x.xml"), "x.xml");
  EXPECT_EQ(marks.at(2), kMarkGrace);
  EXPECT_EQ(marks.at(3), kMarkShortened | kMarkGracePrincipal);
  EXPECT_EQ(marks.at(5), kMarkOrnament | kMarkFermata);
  EXPECT_EQ(marks.at(6), kMarkArpeggio);
  EXPECT_EQ(marks.at(7), kMarkUnevenChord | kMarkOrnament);  // the tremolo is the chord's
  EXPECT_EQ(marks.at(8), kMarkUnevenChord | kMarkOrnament);
  EXPECT_THROW(ReadScoreMarks("<a><b></a>", "bad.xml"), Error);
}

// Every MusicXML file of the corpus is read or refused with ph::Error: nothing else escapes.
TEST(AgreementCorpusSweep, EveryFileReadsOrThrowsPhError) {
  PH_REQUIRE_CORPUS();
  int files = 0;
  int read = 0;
  for (const auto& entry : fs::recursive_directory_iterator(CorpusDir())) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".xml" && ext != ".musicxml" && ext != ".mxl")) {
      continue;
    }
    ++files;
    const std::string name = fs::relative(entry.path(), CorpusDir()).string();
    try {
      const scores::Performance p = scores::ReadPerformance(entry.path());
      ++read;
      for (const scores::Note& n : p.notes) {
        ASSERT_TRUE(n.release_s > n.onset_s && std::isfinite(n.release_s))
            << name << ": " << n.ToString();
      }
      // Read as written, too: the other path through the repeat unfolder.
      scores::ReadOptions as_written;
      as_written.unfold_repeats = false;
      EXPECT_LE(scores::ReadPerformance(entry.path(), as_written).notes.size(), p.notes.size())
          << name << ": more notes as written than unfolded";
    } catch (const Error&) {
      // A refusal with file:line:col is an allowed outcome.
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": escaped a non-ph::Error exception: " << e.what();
    } catch (...) {
      ADD_FAILURE() << name << ": escaped an exception of unknown type";
    }
  }
  EXPECT_GT(files, 400);
  EXPECT_GT(read, files * 9 / 10);  // the corpus is mostly valid MusicXML
}

// One corpus piece and the agreement it must reach with MuseScore 3.
struct Piece {
  const char* path;     // relative to the corpus
  double min_onsets;    // fraction of compared notes with onset and pitch within 2 ms
  double min_releases;  // fraction of compared releases within 5% of the note's length
};

void PrintTo(const Piece& piece, std::ostream* os) {
  *os << piece.path;
}

class MuseScoreAgreement : public ::testing::TestWithParam<Piece> {};

TEST_P(MuseScoreAgreement, OnsetsAndReleasesMatchItsMidiExport) {
  PH_REQUIRE_CORPUS();
  if (!HaveMuseScore()) {
    if (InCi()) FAIL() << "CI=true but mscore3 is not on PATH (scripts/setup.sh installs it)";
    GTEST_SKIP() << "mscore3 not on PATH: install musescore3 to compare with MuseScore";
  }
  const Piece& piece = GetParam();
  const fs::path score = CorpusDir() / piece.path;
  const MidiFile theirs = ReadMidiFile(MuseScoreMidi(score, PH_MIDI_CACHE_DIR));
  const scores::Performance ours = scores::ReadPerformance(score);
  const ScoreMarks marks =
      ReadScoreMarks(RootDocument(ReadFile(score), score.string()), score.string());
  const Agreement a = Compare(ours, theirs, marks);
  std::string listed;
  for (const std::string& m : a.mismatches)
    listed += "\n  " + m;
  SCOPED_TRACE(std::string(piece.path) + ": " + a.ToString() + listed);
  EXPECT_GE(a.compared, 0.8 * a.ours);  // the documented exclusions stay a minority
  EXPECT_NEAR(a.offset_s, 0.0, 0.002);  // MuseScore 3 adds no lead-in
  // The reader times grace notes as MuseScore 3 plays them (scores/reader.h), so although
  // excluded from the counts they must sound at MuseScore's onsets too.
  EXPECT_EQ(a.grace_matched, a.excluded_grace);
  EXPECT_GE(a.OnsetFraction(), piece.min_onsets);
  EXPECT_GE(a.ReleaseFraction(), piece.min_releases);
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, MuseScoreAgreement,
    ::testing::Values(
        // Two one-staff parts, a pickup, grace notes.
        Piece{"BeiwenLiu-MusicAlgorithms/FurElise.xml", 1.0, 1.0},
        Piece{"BeiwenLiu-MusicAlgorithms/Sonata_in_C.xml", 1.0, 1.0},
        // .mxl archives, from music21 and from MuseScore 4.
        Piece{"music21/corpus/mozart/k545/movement1_exposition.mxl", 1.0, 1.0},
        Piece{"pianoplayer/scores/mozart_sonfacile.mxl", 1.0, 1.0},
        // Repeats, D.C. al Fine, two tempos, tremolos, graces.
        Piece{"music21/corpus/schumann_clara/polonaise_op1n4.mxl", 1.0, 1.0},
        // Graces (some of them cue notes), ornaments.
        Piece{"pianoplayer/scores/chopin_valse.xml", 1.0, 1.0},
        // Four and six tempo changes; long ties. In the Couperin, one tie-stop note opening a
        // repeated section is struck again by us on the repeat and not by MuseScore.
        Piece{"pianoplayer/scores/bach_prelude.xml", 1.0, 1.0},
        Piece{"pianoplayer/scores/couperin_baricades.xml", 0.998, 1.0},
        // Fingering, a tempo change, one part per hand.
        Piece{"pianoplayer/scores/mozart_fantasy.xml", 1.0, 1.0},
        // One two-staff part, voices, chords.
        Piece{"osmd-test-data/MuzioClementi_SonatinaOpus36No1_Part1.xml", 1.0, 1.0},
        Piece{"osmd-test-data/Schumann_The_Wild_Horseman_Op._68_No._8.mxl", 1.0, 1.0},
        Piece{"partitura-tests/mozart_k265_var1.musicxml", 1.0, 1.0}),
    [](const ::testing::TestParamInfo<Piece>& param) {
      std::string name = fs::path(param.param.path).stem().string();
      std::replace_if(
          name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
      return name;
    });

}  // namespace
}  // namespace ph::testing
