// The reader's inputs: encodings, .mxl archives, score-timewise, and bad input as ph::Error.
#include <gtest/gtest.h>
#include <zip.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "scores/reader.h"
#include "tests/scores/reader_test_util.h"
#include "tests/test_util.h"

namespace ph::scores {
namespace {

using testing::Divisions;
using testing::Measure;
using testing::Note;
using testing::Read;
using testing::Score;

const std::string kSimple = Score(Measure("1", Divisions(1) + Note("C4", 1) + Note("E4", 1)));

std::string ErrorOf(const std::string& bytes, const std::string& name = "bad.musicxml",
                    const ReadOptions& options = {}) {
  try {
    ReadPerformanceFromBytes(bytes, name, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string Utf16Le(const std::string& ascii, bool bom) {
  std::string out = bom ? std::string("\xFF\xFE", 2) : std::string();
  for (char c : ascii) {
    out.push_back(c);
    out.push_back('\0');
  }
  return out;
}

// A temporary directory for the test, removed at its end.
class TempDir {
 public:
  explicit TempDir(const std::string& purpose = "files") {
    path_ = std::filesystem::temp_directory_path() /
            ("ph_reader_test_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             purpose);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// A zip archive of (name, contents) entries, deflated, built with libzip.
std::string Zip(const std::vector<std::pair<std::string, std::string>>& entries) {
  TempDir dir("zip");
  const std::string file = (dir.path() / "a.zip").string();
  int err = 0;
  zip_t* z = zip_open(file.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  EXPECT_NE(z, nullptr);
  for (const auto& [name, data] : entries) {
    zip_source_t* src = zip_source_buffer(z, data.data(), data.size(), 0);
    EXPECT_GE(zip_file_add(z, name.c_str(), src, ZIP_FL_OVERWRITE), 0);
  }
  EXPECT_EQ(zip_close(z), 0);
  return ::ph::testing::ReadFile(file);
}

std::string Container(const std::string& rootfile) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?><container><rootfiles><rootfile full-path=\"" +
         rootfile +
         "\" media-type=\"application/vnd.recordare.musicxml+xml\"/></rootfiles>"
         "</container>";
}

TEST(ReaderInput, Utf16LittleEndianWithBom) {
  std::string xml = kSimple;
  xml.replace(xml.find("UTF-8"), 5, "UTF-16");
  const Performance p = ReadPerformanceFromBytes(Utf16Le(xml, true), "u16.musicxml");
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.notes[1].pitch, 64);
  EXPECT_EQ(p.notes[1].where.line, Read(kSimple).notes[1].where.line);
  EXPECT_EQ(p.notes[1].where.column, Read(kSimple).notes[1].where.column);
  // Without a BOM, and big-endian with one.
  EXPECT_EQ(ReadPerformanceFromBytes(Utf16Le(xml, false), "x.xml").notes.size(), 2u);
  std::string be = "\xFE\xFF";
  for (char c : xml) {
    be.push_back('\0');
    be.push_back(c);
  }
  EXPECT_EQ(ReadPerformanceFromBytes(be, "x.xml").notes.size(), 2u);
}

TEST(ReaderInput, DeclaredUtf16ButSingleByteAndUtf8Bom) {
  std::string xml = kSimple;
  xml.replace(xml.find("UTF-8"), 5, "UTF-16");
  EXPECT_EQ(Read(xml).notes.size(), 2u);
  EXPECT_EQ(Read("\xEF\xBB\xBF" + kSimple).notes.size(), 2u);
}

TEST(ReaderInput, ScoreTimewise) {
  const std::string xml =
      "<?xml version=\"1.0\"?><score-timewise><part-list><score-part id=\"P1\"><part-name>A"
      "</part-name></score-part><score-part id=\"P2\"/></part-list>"
      "<measure number=\"1\"><part id=\"P1\">" +
      Divisions(1) + Note("C5", 2) + "</part><part id=\"P2\">" + Divisions(1) + Note("C3", 1) +
      Note("D3", 1) + "</part></measure><measure number=\"2\"><part id=\"P1\">" + Note("D5", 1) +
      "</part><part id=\"P2\">" + Note("E3", 1) + "</part></measure></score-timewise>";
  const Performance p = Read(xml);
  ASSERT_EQ(p.parts.size(), 2u);
  EXPECT_EQ(p.parts[0].name, "A");
  ASSERT_EQ(p.notes.size(), 5u);
  EXPECT_EQ(p.notes[2].pitch, 50);
  EXPECT_DOUBLE_EQ(p.notes[2].onset_s, 0.5);
  EXPECT_EQ(p.notes[3].hand, Hand::kLeft);
  EXPECT_DOUBLE_EQ(p.notes[4].onset_s, 1.0);
  EXPECT_EQ(p.notes[4].measure_number, "2");
}

TEST(ReaderInput, MxlWithAndWithoutMimetype) {
  const std::string with = Zip({{"mimetype", "application/vnd.recordare.musicxml"},
                                {"META-INF/container.xml", Container("score/piece.xml")},
                                {"score/piece.xml", kSimple}});
  const Performance p = ReadPerformanceFromBytes(with, "piece.mxl");
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.notes[0].where.file, "piece.mxl:score/piece.xml");
  EXPECT_GT(p.notes[0].where.line, 0);
  EXPECT_EQ(p.source, "piece.mxl");
  EXPECT_EQ(p.title, "piece");
  const std::string without =
      Zip({{"META-INF/container.xml", Container("a.musicxml")}, {"a.musicxml", kSimple}});
  EXPECT_EQ(ReadPerformanceFromBytes(without, "b.mxl").notes.size(), 2u);
  // UTF-16 inside the archive.
  const std::string u16 =
      Zip({{"META-INF/container.xml", Container("a.xml")}, {"a.xml", Utf16Le(kSimple, true)}});
  EXPECT_EQ(ReadPerformanceFromBytes(u16, "c.mxl").notes.size(), 2u);
}

TEST(ReaderInput, MxlFromAFile) {
  TempDir dir;
  const auto path = dir.path() / "on_disk.mxl";
  {
    std::ofstream out(path, std::ios::binary);
    out << Zip({{"META-INF/container.xml", Container("s.xml")}, {"s.xml", kSimple}});
  }
  const Performance p = ReadPerformance(path);
  EXPECT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.title, "on_disk");
}

TEST(ReaderInput, MxlBadRootfiles) {
  const std::string missing = ErrorOf(
      Zip({{"META-INF/container.xml", Container("gone.xml")}, {"s.xml", kSimple}}), "m.mxl");
  EXPECT_NE(missing.find("m.mxl"), std::string::npos) << missing;
  EXPECT_NE(missing.find("gone.xml"), std::string::npos) << missing;
  for (const std::string evil : {"../evil.xml", "/etc/evil.xml", "a/../../evil.xml"}) {
    const std::string e =
        ErrorOf(Zip({{"META-INF/container.xml", Container(evil)}, {"s.xml", kSimple}}), "e.mxl");
    EXPECT_NE(e.find("outside the archive"), std::string::npos) << e;
  }
  const std::string no_container = ErrorOf(Zip({{"a.txt", "x"}}), "n.mxl");
  EXPECT_NE(no_container.find("container.xml"), std::string::npos) << no_container;
  const std::string broken_container =
      ErrorOf(Zip({{"META-INF/container.xml", "<container><rootfiles>"}}), "b.mxl");
  EXPECT_NE(broken_container.find("b.mxl:META-INF/container.xml:1:"), std::string::npos)
      << broken_container;
  EXPECT_NE(ErrorOf("PK\x03\x04garbage", "g.mxl").find("g.mxl"), std::string::npos);
}

TEST(ReaderInput, MxlInflatingPastTheLimit) {
  // 4 MB of one repeated note compresses to a few kB.
  std::string big = kSimple;
  big.insert(big.find("</score-partwise>"), std::string(4 << 20, ' '));
  const std::string archive = Zip({{"META-INF/container.xml", Container("s.xml")}, {"s.xml", big}});
  EXPECT_LT(archive.size(), 100000u);
  ReadOptions o;
  o.max_inflated_bytes = 1 << 20;
  const std::string e = ErrorOf(archive, "bomb.mxl", o);
  EXPECT_NE(e.find("max_inflated_bytes"), std::string::npos) << e;
  // The header lies: patch the uncompressed size in both the local and central headers.
  std::string lying = archive;
  const std::string name = "s.xml";
  for (std::size_t at = lying.find(name); at != std::string::npos; at = lying.find(name, at + 1)) {
    // Local header: size at name - 30 + 22; central: name - 46 + 24.
    const bool central = at >= 46 && lying.compare(at - 46, 4, "PK\x01\x02") == 0;
    const bool local = at >= 30 && lying.compare(at - 30, 4, "PK\x03\x04") == 0;
    const std::size_t field = central ? at - 46 + 24 : local ? at - 30 + 22 : std::string::npos;
    if (field != std::string::npos) lying.replace(field, 4, std::string("\x10\x00\x00\x00", 4));
  }
  EXPECT_NE(ErrorOf(lying, "liar.mxl", o).find("liar.mxl"), std::string::npos);
  // Within the limit it reads.
  EXPECT_EQ(ReadPerformanceFromBytes(archive, "ok.mxl").notes.size(), 2u);
}

TEST(ReaderBadInput, MalformedXmlHasLineAndColumn) {
  const std::string e = ErrorOf(
      "<?xml version=\"1.0\"?>\n<score-partwise>\n  <part-list>\n"
      "  </part-lst>\n");
  EXPECT_NE(e.find("bad.musicxml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed XML"), std::string::npos) << e;
  const std::string truncated = ErrorOf(kSimple.substr(0, kSimple.size() / 2));
  EXPECT_NE(truncated.find("bad.musicxml:"), std::string::npos) << truncated;
}

TEST(ReaderBadInput, MissingDivisions) {
  // Without <divisions> and without a <type> to time the note by: an error at the note.
  const std::string xml = Score(Measure("1", Note("C4", 1)));
  const std::string e = ErrorOf(xml);
  EXPECT_NE(e.find("divisions"), std::string::npos) << e;
  const int line =
      1 + static_cast<int>(std::count(xml.begin(), xml.begin() + xml.find("<note>"), '\n'));
  EXPECT_NE(e.find("bad.musicxml:" + std::to_string(line) + ":1:"), std::string::npos) << e;
  // With a <type>, as MuseScore: read with a warning, unless strict.
  const std::string typed = Score(
      Measure("1", Note("C4", 1, "<type>half</type>") + Note("D4", 1, "<type>quarter</type>")));
  const Performance p = Read(typed);
  ASSERT_EQ(p.notes.size(), 2u);
  EXPECT_DOUBLE_EQ(p.notes[1].onset_s, 1.0);
  EXPECT_EQ(p.warnings.size(), 1u);
  ReadOptions strict;
  strict.strict_divisions = true;
  EXPECT_NE(ErrorOf(typed, "s.xml", strict).find("divisions"), std::string::npos);
}

TEST(ReaderBadInput, NegativeAndAbsurdDurations) {
  const std::string neg = ErrorOf(Score(Measure(
      "1", Divisions(1) + "<note><pitch><step>C</step><octave>4</octave></pitch><duration>-1"
                          "</duration></note>")));
  EXPECT_NE(neg.find("negative"), std::string::npos) << neg;
  EXPECT_NE(neg.find("bad.musicxml:"), std::string::npos) << neg;
  const std::string huge = ErrorOf(Score(Measure("1", Divisions(1) + Note("C4", 2000000))));
  EXPECT_NE(huge.find("absurd"), std::string::npos) << huge;
  // Formatted as %g, not as hundreds of digits.
  const std::string astronomic = ErrorOf(Score(Measure(
      "1", Divisions(1) + "<note><pitch><step>C</step><octave>4</octave></pitch><duration>1e300"
                          "</duration></note>")));
  EXPECT_NE(astronomic.find("1e+300 quarter notes"), std::string::npos) << astronomic;
  EXPECT_LT(astronomic.size(), 200u) << astronomic;
  // Many notes each sane, together a measure past any sane length.
  std::string many;
  for (int i = 0; i < 100; ++i)
    many += Note("C4", 1000);
  const std::string long_measure = ErrorOf(Score(Measure("1", Divisions(10) + many)));
  EXPECT_NE(long_measure.find("quarter notes"), std::string::npos) << long_measure;
  EXPECT_NE(ErrorOf(Score(Measure("1", Divisions(0) + Note("C4", 1)))).find("divisions"),
            std::string::npos);
  const std::string nan =
      ErrorOf(Score(Measure("1", Divisions(1) + "<note><pitch><step>C</step><octave>4</octave>"
                                                "</pitch><duration>x</duration></note>")));
  EXPECT_NE(nan.find("not a number"), std::string::npos) << nan;
  const std::string alter = ErrorOf(Score(
      Measure("1", Divisions(1) + "<note><pitch><step>C</step><alter>-100</alter><octave>4</octave>"
                                  "</pitch><duration>1</duration></note>")));
  EXPECT_NE(alter.find("<alter> -100 is out of range"), std::string::npos) << alter;
  EXPECT_EQ(alter.find("not a number"), std::string::npos) << alter;
  EXPECT_NE(ErrorOf(Score(Measure("1", Divisions(1) + Note("H4", 1)))).find("step"),
            std::string::npos);
}

TEST(ReaderBadInput, UnknownRootAndNoParts) {
  const std::string e = ErrorOf("<?xml version=\"1.0\"?>\n<opus><x/></opus>");
  EXPECT_NE(e.find("bad.musicxml:2:1: unknown root element <opus>"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("<score-partwise><part-list/></score-partwise>").find("no <part>"),
            std::string::npos);
  EXPECT_NE(ErrorOf("").find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf("  \n ").find("empty"), std::string::npos);
}

TEST(ReaderBadInput, FilesThatAreNotScores) {
  TempDir dir;
  const auto read_error = [](const std::filesystem::path& p) -> std::string {
    try {
      ReadPerformance(p);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_NE(read_error(dir.path()).find("directory"), std::string::npos);
  EXPECT_NE(read_error(dir.path() / "missing.xml").find("no such file"), std::string::npos);
  // A device would never end.
  if (std::filesystem::exists("/dev/zero")) {
    EXPECT_NE(read_error("/dev/zero").find("not a regular file"), std::string::npos);
  }
  const auto empty = dir.path() / "empty.musicxml";
  std::ofstream(empty).close();
  const std::string e = read_error(empty);
  EXPECT_NE(e.find(empty.string() + ": the file is empty"), std::string::npos) << e;
}

TEST(ReaderBadInput, EveryPrefixOfAScoreReadsOrThrowsError) {
  // Truncation anywhere must not crash: each prefix reads or throws ph::Error.
  const std::string xml = Score(Measure("1", Divisions(2) + Note("C4", 2, "<tie type=\"start\"/>") +
                                                 Note("C4", 2, "<tie type=\"stop\"/>")));
  int errors = 0;
  for (std::size_t n = 0; n <= xml.size(); n += 7) {
    try {
      ReadPerformanceFromBytes(xml.substr(0, n), "prefix.xml");
    } catch (const Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 0);
}

}  // namespace
}  // namespace ph::scores
