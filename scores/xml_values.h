// Small parsers of MusicXML element values: trimmed text, numbers, note types, fingers and
// dynamics marks.
#pragma once

#include <pugixml.hpp>

#include <optional>
#include <string>

namespace ph::scores {

// `s` without leading and trailing white space.
std::string Trim(const std::string& s);

// The trimmed text of an element (empty for a missing one).
std::string TextOf(pugi::xml_node node);

// A number in an element's text; std::nullopt when absent or not a finite number.
std::optional<double> NumberOf(const std::string& text);

// The nearest integer to the number in `text`, `fallback` when there is none or it exceeds 1e6.
int IntOr(const std::string& text, int fallback);

// The first number in a text like "c. 120" or "120-126".
std::optional<double> FirstNumberIn(const std::string& text);

// Quarter notes of a note type name ("quarter", "16th": <type> and <beat-unit> values), 0 when
// unknown.
double QuartersOfType(const std::string& type);

// The length in quarter notes that a note's <type>, dots and <time-modification> give; 0
// without a known type.
double QuartersOfNoteType(pugi::xml_node note);

// Finger 1…5 from a fingering text; "3-1" and "3 1" (substitutions) give the first finger.
// std::nullopt for anything else ("0", "6", "12", "something").
std::optional<int> ParseFinger(const std::string& text);

// MIDI velocity of a dynamics mark element name ("p", "mf", "sfz"…), as MuseScore plays them;
// 0 when the name is not a dynamics mark.
int VelocityOfDynamicsMark(const std::string& mark);

}  // namespace ph::scores
