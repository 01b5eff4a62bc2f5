// Speed of the score reader: Für Elise from the corpus and a generated 5,000-note score, each
// from bytes in memory and from a file.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "scores/reader.h"
#include "tests/test_util.h"

namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* const kSteps[] = {"C", "D", "E", "F", "G", "A", "B"};

// One <note> of the generated score; `step` counts diatonic steps from C4.
std::string GeneratedNote(int step, int duration, const char* type, int staff, int voice,
                          bool chord, int finger, const char* tie) {
  const int octave = 4 + (step >= 0 ? step / 7 : -((6 - step) / 7));
  const int letter = ((step % 7) + 7) % 7;
  std::string s = "<note>";
  if (chord) s += "<chord/>";
  s += "<pitch><step>" + std::string(kSteps[letter]) + "</step><octave>" + std::to_string(octave) +
       "</octave></pitch><duration>" + std::to_string(duration) + "</duration>";
  if (*tie) s += "<tie type=\"" + std::string(tie) + "\"/>";
  s += "<voice>" + std::to_string(voice) + "</voice><type>" + type + "</type><staff>" +
       std::to_string(staff) + "</staff>";
  s += "<notations>";
  if (*tie) s += "<tied type=\"" + std::string(tie) + "\"/>";
  if (finger > 0) {
    s += "<technical><fingering>" + std::to_string(finger) + "</fingering></technical>";
  }
  s += "</notations></note>\n";
  return s;
}

// A piano score of `target` key presses (tied notes count once): one part on two staves in 4/4; the
// right hand plays eighth-note dyads with fingering, its last dyad of each measure tied over the
// bar line; the left hand plays quarter-note triads after a <backup>; the tempo changes every 8
// measures.
std::string GenerateScore(int target) {
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<score-partwise version=\"3.1\">\n"
      "<work><work-title>Generated</work-title></work>\n<part-list><score-part id=\"P1\">"
      "<part-name>Piano</part-name></score-part></part-list>\n<part id=\"P1\">\n";
  int written = 0;
  for (int m = 0; written < target; ++m) {
    xml += "<measure number=\"" + std::to_string(m + 1) + "\">\n";
    if (m == 0) {
      xml +=
          "<attributes><divisions>2</divisions><key><fifths>0</fifths></key><time><beats>4"
          "</beats><beat-type>4</beat-type></time><staves>2</staves><clef number=\"1\"><sign>G"
          "</sign><line>2</line></clef><clef number=\"2\"><sign>F</sign><line>4</line></clef>"
          "</attributes>\n";
    }
    if (m % 8 == 0) {
      xml +=
          "<direction placement=\"above\"><direction-type><metronome><beat-unit>quarter"
          "</beat-unit><per-minute>" +
          std::to_string(96 + 8 * (m / 8 % 5)) +
          "</per-minute></metronome></direction-type>"
          "<sound tempo=\"" +
          std::to_string(96 + 8 * (m / 8 % 5)) + "\"/></direction>\n";
    }
    // Right hand: the first dyad continues the tie from the previous measure. A measure adds
    // 26 key presses (14 + 12), the last one ties over to nothing.
    const bool last = written + 26 >= target;
    for (int e = 0; e < 8; ++e) {
      const int step = e == 0 || e == 7 ? 4 : (m + e) % 7 + 2;
      const bool tie_stop = e == 0 && m > 0;
      const char* tie = e == 7 && !last ? "start" : (tie_stop ? "stop" : "");
      xml += GeneratedNote(step, 1, "eighth", 1, 1, false, 1 + e % 5, tie);
      xml += GeneratedNote(step + 2, 1, "eighth", 1, 1, true, 3 + e % 3, tie);
      if (!tie_stop) written += 2;
    }
    xml += "<backup><duration>8</duration></backup>\n";
    for (int q = 0; q < 4; ++q) {
      const int root = -14 + (m + q) % 5;
      xml += GeneratedNote(root, 2, "quarter", 2, 2, false, 5, "");
      xml += GeneratedNote(root + 2, 2, "quarter", 2, 2, true, 0, "");
      xml += GeneratedNote(root + 4, 2, "quarter", 2, 2, true, 1, "");
      written += 3;
    }
    xml += "</measure>\n";
  }
  xml += "</part>\n</score-partwise>\n";
  return xml;
}

void Report(benchmark::State& state, const ph::scores::Performance& p, std::size_t bytes) {
  state.counters["notes"] = static_cast<double>(p.notes.size());
  state.counters["fingered"] = p.CountFingered();
  state.counters["tempos"] = static_cast<double>(p.tempo_map.size());
  state.counters["warnings"] = static_cast<double>(p.warnings.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

void FromBytes(benchmark::State& state, const std::string& bytes, const std::string& name) {
  ph::scores::Performance p;
  for (auto _ : state) {
    p = ph::scores::ReadPerformanceFromBytes(bytes, name);
    benchmark::DoNotOptimize(p.notes.data());
  }
  Report(state, p, bytes.size());
}

void FromFile(benchmark::State& state, const fs::path& path) {
  ph::scores::Performance p;
  for (auto _ : state) {
    p = ph::scores::ReadPerformance(path);
    benchmark::DoNotOptimize(p.notes.data());
  }
  Report(state, p, fs::file_size(path));
}

fs::path CorpusFile(benchmark::State& state, const char* relative) {
  const fs::path corpus = ph::testing::CorpusDir();
  if (corpus.empty() || !fs::exists(corpus / relative)) {
    state.SkipWithError("shared corpus not found (set PH_CORPUS_DIR)");
    return {};
  }
  return corpus / relative;
}

constexpr const char* kFurElise = "BeiwenLiu-MusicAlgorithms/FurElise.xml";
constexpr const char* kImpromptu = "BeiwenLiu-MusicAlgorithms/Chopin_Fantasie_Impromptu.xml";

void BM_FurEliseFromBytes(benchmark::State& state) {
  const fs::path path = CorpusFile(state, kFurElise);
  if (!path.empty()) FromBytes(state, Slurp(path), "FurElise.xml");
}
BENCHMARK(BM_FurEliseFromBytes)->Unit(benchmark::kMillisecond);

void BM_FurEliseFromFile(benchmark::State& state) {
  const fs::path path = CorpusFile(state, kFurElise);
  if (!path.empty()) FromFile(state, path);
}
BENCHMARK(BM_FurEliseFromFile)->Unit(benchmark::kMillisecond);

void BM_FantaisieImpromptuFromFile(benchmark::State& state) {
  const fs::path path = CorpusFile(state, kImpromptu);
  if (!path.empty()) FromFile(state, path);
}
BENCHMARK(BM_FantaisieImpromptuFromFile)->Unit(benchmark::kMillisecond);

void BM_Generated5000FromBytes(benchmark::State& state) {
  FromBytes(state, GenerateScore(5000), "generated.musicxml");
}
BENCHMARK(BM_Generated5000FromBytes)->Unit(benchmark::kMillisecond);

void BM_Generated5000FromFile(benchmark::State& state) {
  const fs::path path = fs::temp_directory_path() / "ph_reader_benchmark_5000.musicxml";
  std::ofstream(path, std::ios::binary) << GenerateScore(5000);
  FromFile(state, path);
  fs::remove(path);
}
BENCHMARK(BM_Generated5000FromFile)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
