// Small MusicXML snippets for the reader tests, built in code so each test states its input.
#pragma once

#include <string>

#include "scores/reader.h"

namespace ph::scores::testing {

// <note> of a pitch ("C4", "F#3", "Bb5") lasting `duration` divisions; `extra` goes inside the
// note after <duration> (voice, staff, tie, notations…); `before` before <pitch> (chord, grace).
inline std::string Note(const std::string& pitch, int duration, const std::string& extra = "",
                        const std::string& before = "") {
  std::string step(1, pitch[0]);
  std::string alter;
  std::size_t i = 1;
  if (pitch[i] == '#')
    alter = "<alter>1</alter>", ++i;
  else if (pitch[i] == 'b')
    alter = "<alter>-1</alter>", ++i;
  const std::string octave = pitch.substr(i);
  std::string s = "<note>" + before + "<pitch><step>" + step + "</step>" + alter + "<octave>" +
                  octave + "</octave></pitch>";
  if (duration > 0) s += "<duration>" + std::to_string(duration) + "</duration>";
  return s + extra + "</note>\n";
}

inline std::string Rest(int duration, const std::string& extra = "") {
  return "<note><rest/><duration>" + std::to_string(duration) + "</duration>" + extra + "</note>\n";
}

inline std::string Backup(int duration) {
  return "<backup><duration>" + std::to_string(duration) + "</duration></backup>\n";
}

inline std::string Forward(int duration) {
  return "<forward><duration>" + std::to_string(duration) + "</duration></forward>\n";
}

inline std::string Divisions(int d, const std::string& extra = "") {
  return "<attributes><divisions>" + std::to_string(d) + "</divisions>" + extra + "</attributes>\n";
}

inline std::string Tempo(double bpm) {
  return "<direction><direction-type><words>tempo</words></direction-type><sound tempo=\"" +
         std::to_string(bpm) + "\"/></direction>\n";
}

inline std::string Measure(const std::string& number, const std::string& body,
                           const std::string& attrs = "") {
  return "<measure number=\"" + number + "\"" + attrs + ">\n" + body + "</measure>\n";
}

// A score-partwise document with one part per body (ids P1, P2, …).
inline std::string Score(const std::vector<std::string>& part_bodies,
                         const std::string& header = "") {
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<score-partwise version=\"3.1\">\n" +
                  header + "<part-list>\n";
  for (std::size_t i = 0; i < part_bodies.size(); ++i) {
    s += "<score-part id=\"P" + std::to_string(i + 1) + "\"><part-name>Part " +
         std::to_string(i + 1) + "</part-name></score-part>\n";
  }
  s += "</part-list>\n";
  for (std::size_t i = 0; i < part_bodies.size(); ++i) {
    s += "<part id=\"P" + std::to_string(i + 1) + "\">\n" + part_bodies[i] + "</part>\n";
  }
  return s + "</score-partwise>\n";
}

inline std::string Score(const std::string& part_body, const std::string& header = "") {
  return Score(std::vector<std::string>{part_body}, header);
}

inline Performance Read(const std::string& xml, const ReadOptions& options = {}) {
  return ReadPerformanceFromBytes(xml, "test.musicxml", options);
}

}  // namespace ph::scores::testing
