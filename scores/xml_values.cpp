// Parsing the text of MusicXML elements into numbers, lengths, fingers and velocities.
#include "scores/xml_values.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace ph::scores {

std::string Trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a])))
    ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1])))
    --b;
  return s.substr(a, b - a);
}

std::string TextOf(pugi::xml_node node) {
  return Trim(node.child_value());
}

// A number in an element's text; std::nullopt when absent or not a finite number.
std::optional<double> NumberOf(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v)) return std::nullopt;
  return v;
}

int IntOr(const std::string& text, int fallback) {
  const auto v = NumberOf(text);
  if (!v || std::fabs(*v) > 1e6) return fallback;
  return static_cast<int>(std::lround(*v));
}

// The first number in a text like "c. 120" or "120-126".
std::optional<double> FirstNumberIn(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(text[i]))) return NumberOf(text.substr(i));
  }
  return std::nullopt;
}

// Quarter notes of a note type name (beat-unit values), 0 when unknown.
double QuartersOfType(const std::string& type) {
  static const std::pair<const char*, double> kTypes[] = {
      {"maxima", 32},  {"long", 16},     {"breve", 8},       {"whole", 4},
      {"half", 2},     {"quarter", 1},   {"eighth", 0.5},    {"16th", 0.25},
      {"32nd", 0.125}, {"64th", 0.0625}, {"128th", 0.03125}, {"256th", 0.015625}};
  for (const auto& [name, q] : kTypes) {
    if (type == name) return q;
  }
  return 0;
}

// The length in quarters that a note's <type>, dots and <time-modification> give; 0 without
// a known type.
double QuartersOfNoteType(pugi::xml_node note) {
  double q = QuartersOfType(TextOf(note.child("type")));
  if (q <= 0) return 0;
  double add = q / 2;
  for (pugi::xml_node d = note.child("dot"); d; d = d.next_sibling("dot")) {
    q += add;
    add /= 2;
  }
  if (pugi::xml_node tm = note.child("time-modification")) {
    const auto actual = NumberOf(TextOf(tm.child("actual-notes")));
    const auto normal = NumberOf(TextOf(tm.child("normal-notes")));
    if (actual && normal && *actual > 0 && *normal > 0) q = q * *normal / *actual;
  }
  return q;
}

// Finger 1…5 from a fingering text. "3-1" and "3 1" (substitutions) keep the first finger.
std::optional<int> ParseFinger(const std::string& raw) {
  std::string s = Trim(raw);
  while (!s.empty() && (s.front() == '(' || s.front() == '['))
    s.erase(s.begin());
  if (s.empty() || s[0] < '1' || s[0] > '5') return std::nullopt;
  if (s.size() > 1 && std::isdigit(static_cast<unsigned char>(s[1]))) return std::nullopt;
  return s[0] - '0';
}

int VelocityOfDynamicsMark(const std::string& mark) {
  static const std::pair<const char*, int> kMarks[] = {
      {"pppppp", 1},  {"ppppp", 5},    {"pppp", 10},  {"ppp", 16}, {"pp", 33},   {"p", 49},
      {"mp", 64},     {"mf", 80},      {"f", 96},     {"ff", 112}, {"fff", 126}, {"ffff", 127},
      {"fffff", 127}, {"ffffff", 127}, {"fp", 96},    {"sf", 112}, {"sfz", 112}, {"sff", 126},
      {"sffz", 126},  {"sfp", 112},    {"sfpp", 112}, {"rf", 112}, {"rfz", 112}, {"fz", 112},
      {"pf", 49},     {"sfzp", 112}};
  for (const auto& [name, v] : kMarks) {
    if (mark == name) return v;
  }
  return 0;
}

}  // namespace ph::scores
