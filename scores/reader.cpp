// ReadPerformance: loading a MusicXML or .mxl file, parsing it and reading its parts.
#include "scores/reader.h"

#include <fstream>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>
#include <system_error>

#include "core/error.h"
#include "scores/mxl_archive.h"
#include "scores/part_reader.h"
#include "scores/performance_builder.h"
#include "scores/text_encoding.h"

namespace ph::scores {
namespace {

std::string Trimmed(const char* s) {
  std::string t = s;
  const auto a = t.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = t.find_last_not_of(" \t\r\n");
  return t.substr(a, b - a + 1);
}

std::string FindTitle(pugi::xml_node root) {
  std::string t = Trimmed(root.child("work").child("work-title").child_value());
  if (!t.empty()) return t;
  t = Trimmed(root.child("movement-title").child_value());
  if (!t.empty()) return t;
  for (pugi::xml_node credit : root.children("credit")) {
    bool is_title = false;
    for (pugi::xml_node type : credit.children("credit-type"))
      is_title = is_title || Trimmed(type.child_value()) == "title";
    if (!is_title) continue;
    std::string words;
    for (pugi::xml_node w : credit.children("credit-words")) {
      const std::string s = Trimmed(w.child_value());
      if (s.empty()) continue;
      if (!words.empty()) words += " ";
      words += s;
    }
    if (!words.empty()) return words;
  }
  return "";
}

// The measures of each part, in document order, for both score-partwise and score-timewise.
std::vector<std::pair<Part, std::vector<MeasureNodes>>> CollectParts(pugi::xml_node root,
                                                                     const DocContext& ctx) {
  std::map<std::string, std::string> names;
  std::vector<std::string> listed;
  for (pugi::xml_node sp : root.child("part-list").children("score-part")) {
    const std::string id = sp.attribute("id").value();
    names[id] = Trimmed(sp.child("part-name").child_value());
    listed.push_back(id);
  }
  std::vector<std::pair<Part, std::vector<MeasureNodes>>> parts;
  std::map<std::string, std::size_t> index;
  const auto part_of = [&](const std::string& id) -> std::vector<MeasureNodes>& {
    auto it = index.find(id);
    if (it == index.end()) {
      Part p;
      p.id = id;
      p.name = names.count(id) ? names[id] : "";
      it = index.emplace(id, parts.size()).first;
      parts.push_back({p, {}});
    }
    return parts[it->second].second;
  };
  if (std::string(root.name()) == "score-partwise") {
    for (pugi::xml_node part : root.children("part")) {
      std::vector<MeasureNodes>& measures = part_of(part.attribute("id").value());
      for (pugi::xml_node m : part.children("measure"))
        measures.push_back({m, m});
    }
  } else {
    for (pugi::xml_node m : root.children("measure")) {
      for (pugi::xml_node part : m.children("part"))
        part_of(part.attribute("id").value()).push_back({m, part});
    }
  }
  if (parts.empty()) throw Error(ctx.At(root), "the score has no <part>; nothing to play");
  return parts;
}

Performance ReadDocument(const std::string& text, const std::string& doc_name,
                         const std::string& stem, const ReadOptions& options,
                         std::vector<Warning> warnings) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(SourceLocation{doc_name}, "the file is empty; expected a MusicXML score");
  }
  const LineIndex lines(text);
  DocContext ctx{doc_name, &lines, &warnings};
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    SourceLocation where{doc_name};
    lines.Locate(parsed.offset, &where.line, &where.column);
    throw Error(where, std::string("malformed XML: ") + parsed.description());
  }
  const pugi::xml_node root = doc.document_element();
  const std::string root_name = root.name();
  if (root_name != "score-partwise" && root_name != "score-timewise") {
    throw Error(ctx.At(root), "unknown root element <" + root_name +
                                  ">: expected a MusicXML <score-partwise> or <score-timewise>");
  }
  Performance out;
  out.title = FindTitle(root);
  if (out.title.empty()) out.title = stem;
  std::vector<WrittenPart> parts;
  for (const auto& [info, measures] : CollectParts(root, ctx))
    parts.push_back(
        ReadPart(info, measures, ctx, {options.strict_divisions, options.spread_chord_fingerings}));
  if (parts[0].measures.empty()) throw Error(ctx.At(root), "the first part has no <measure>");
  out.warnings = std::move(warnings);
  BuildPerformance(parts, options, &out);
  // Warnings are per written element: a repeated measure must not repeat them.
  std::set<std::string> seen;
  std::vector<Warning> unique;
  for (Warning& w : out.warnings) {
    if (seen.insert(w.ToString()).second) unique.push_back(std::move(w));
  }
  out.warnings = std::move(unique);
  return out;
}

std::string StemOf(const std::string& name) {
  const std::filesystem::path p(name);
  return p.stem().string();
}

}  // namespace

Performance ReadPerformanceFromBytes(std::string_view bytes, const std::string& name,
                                     const ReadOptions& options) {
  std::vector<Warning> warnings;
  if (LooksLikeZip(bytes)) {
    const MxlRoot root = ExtractMxlRoot(bytes, name, options.max_inflated_bytes, &warnings);
    Performance p = ReadDocument(ToUtf8(root.bytes), name + ":" + root.path, StemOf(name), options,
                                 std::move(warnings));
    p.source = name;
    return p;
  }
  Performance p = ReadDocument(ToUtf8(bytes), name, StemOf(name), options, std::move(warnings));
  p.source = name;
  return p;
}

Performance ReadPerformance(const std::filesystem::path& path, const ReadOptions& options) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw Error(SourceLocation{name}, "no such file");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(SourceLocation{name}, "is a directory, not a score file");
  }
  // Devices and pipes could be read forever.
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error(SourceLocation{name}, "is not a regular file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > options.max_file_bytes) {
    throw Error(SourceLocation{name}, "is " + std::to_string(size) + " bytes, more than " +
                                          std::to_string(options.max_file_bytes) +
                                          " (max_file_bytes); not a score");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(SourceLocation{name}, "cannot open the file for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw Error(SourceLocation{name}, "cannot read the file");
  const std::string bytes = buf.str();
  if (bytes.empty())
    throw Error(SourceLocation{name}, "the file is empty; expected a MusicXML score");
  return ReadPerformanceFromBytes(bytes, name, options);
}

}  // namespace ph::scores
