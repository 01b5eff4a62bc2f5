// Reading .mxl archives with libzip from memory, with size limits against zip bombs.
#include "scores/mxl_archive.h"

#include <zip.h>

#include <memory>
#include <pugixml.hpp>

#include "core/error.h"
#include "scores/text_encoding.h"

namespace ph::scores {
namespace {

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
struct ZipFileCloser {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};
using ZipPtr = std::unique_ptr<zip_t, ZipCloser>;
using ZipFilePtr = std::unique_ptr<zip_file_t, ZipFileCloser>;

ZipPtr OpenArchive(std::string_view bytes, const std::string& name) {
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* src = zip_source_buffer_create(bytes.data(), bytes.size(), 0, &error);
  if (src == nullptr) {
    zip_error_fini(&error);
    throw Error(SourceLocation{name}, "cannot read the .mxl archive");
  }
  zip_t* z = zip_open_from_source(src, ZIP_RDONLY, &error);
  if (z == nullptr) {
    const std::string why = zip_error_strerror(&error);
    zip_source_free(src);
    zip_error_fini(&error);
    throw Error(SourceLocation{name}, "not a readable .mxl (zip) archive: " + why);
  }
  zip_error_fini(&error);
  return ZipPtr(z);
}

// Reads one entry, refusing it when its header or its inflated bytes exceed `limit`.
std::string ReadEntry(zip_t* z, zip_int64_t index, const std::string& where, std::size_t limit) {
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(z, static_cast<zip_uint64_t>(index), 0, &st) != 0) {
    throw Error(SourceLocation{where}, "cannot read this entry of the archive");
  }
  if ((st.valid & ZIP_STAT_SIZE) && st.size > limit) {
    throw Error(SourceLocation{where}, "inflates to " + std::to_string(st.size) +
                                           " bytes, more than the limit of " +
                                           std::to_string(limit) + " (max_inflated_bytes)");
  }
  ZipFilePtr f(zip_fopen_index(z, static_cast<zip_uint64_t>(index), 0));
  if (!f) throw Error(SourceLocation{where}, "cannot open this entry of the archive");
  std::string out;
  char buf[1 << 15];
  while (true) {
    const zip_int64_t n = zip_fread(f.get(), buf, sizeof buf);
    if (n < 0) throw Error(SourceLocation{where}, "the archive entry is corrupt");
    if (n == 0) break;
    // The header can lie about the size: count what actually comes out.
    if (out.size() + static_cast<std::size_t>(n) > limit) {
      throw Error(SourceLocation{where}, "inflates past the limit of " + std::to_string(limit) +
                                             " bytes (max_inflated_bytes)");
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A rootfile path must name a file inside the archive: relative, without "..".
bool IsSafeEntryPath(const std::string& path) {
  if (path.empty() || path[0] == '/' || path[0] == '\\') return false;
  if (path.size() > 1 && path[1] == ':') return false;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find_first_of("/\\", start);
    if (end == std::string::npos) end = path.size();
    if (path.compare(start, end - start, "..") == 0) return false;
    start = end + 1;
  }
  return true;
}

std::string RootfileFromContainer(zip_t* z, zip_int64_t index, const std::string& name,
                                  std::size_t limit) {
  const std::string where = name + ":META-INF/container.xml";
  const std::string text = ToUtf8(ReadEntry(z, index, where, limit));
  pugi::xml_document doc;
  const pugi::xml_parse_result ok =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!ok) {
    int line = 0, col = 0;
    LineIndex(text).Locate(ok.offset, &line, &col);
    throw Error(SourceLocation{where, line, col},
                std::string("malformed XML: ") + ok.description());
  }
  for (pugi::xml_node rf : doc.child("container").child("rootfiles").children("rootfile")) {
    const std::string path = rf.attribute("full-path").as_string();
    if (!path.empty()) return path;
  }
  throw Error(SourceLocation{where}, "no <rootfile full-path=...> in container.xml");
}

}  // namespace

bool LooksLikeZip(std::string_view bytes) {
  return bytes.size() >= 4 && bytes.substr(0, 4) == std::string_view("PK\x03\x04", 4);
}

MxlRoot ExtractMxlRoot(std::string_view bytes, const std::string& name,
                       std::size_t max_inflated_bytes, std::vector<Warning>* warnings) {
  ZipPtr z = OpenArchive(bytes, name);
  std::string root;
  const zip_int64_t container = zip_name_locate(z.get(), "META-INF/container.xml", 0);
  if (container >= 0) {
    root = RootfileFromContainer(z.get(), container, name, max_inflated_bytes);
  } else {
    // No container: accept the archive when exactly one MusicXML file sits at its top level.
    const zip_int64_t n = zip_get_num_entries(z.get(), 0);
    int found = 0;
    for (zip_int64_t i = 0; i < n; ++i) {
      const char* entry = zip_get_name(z.get(), static_cast<zip_uint64_t>(i), 0);
      if (entry == nullptr) continue;
      const std::string e = entry;
      if (e.find('/') == std::string::npos && (EndsWith(e, ".xml") || EndsWith(e, ".musicxml"))) {
        root = e;
        ++found;
      }
    }
    if (found != 1) {
      throw Error(SourceLocation{name},
                  "the .mxl archive has no META-INF/container.xml naming its score");
    }
    warnings->push_back({SourceLocation{name}, "no META-INF/container.xml; reading " + root});
  }
  if (!IsSafeEntryPath(root)) {
    throw Error(SourceLocation{name},
                "the rootfile \"" + root + "\" points outside the archive; refusing to read it");
  }
  const zip_int64_t index = zip_name_locate(z.get(), root.c_str(), 0);
  if (index < 0) {
    throw Error(
        SourceLocation{name},
        "the rootfile \"" + root + "\" named in META-INF/container.xml is not in the archive");
  }
  MxlRoot out;
  out.path = root;
  out.bytes = ReadEntry(z.get(), index, name + ":" + root, max_inflated_bytes);
  return out;
}

}  // namespace ph::scores
