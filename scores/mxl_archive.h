// Extracting the root MusicXML document of a compressed .mxl archive.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "scores/performance.h"

namespace ph::scores {

// True when `bytes` start with a zip local-file signature ("PK\3\4").
bool LooksLikeZip(std::string_view bytes);

struct MxlRoot {
  std::string path;   // the root file's name inside the archive, e.g. "score.xml"
  std::string bytes;  // its contents, not yet decoded
};

// Follows META-INF/container.xml to the first rootfile (the `mimetype` entry is not required).
// Without a container.xml, the single .xml/.musicxml file at the top of the archive is used,
// with a warning. Throws ph::Error naming `name` when the archive cannot be opened, the
// rootfile is missing, its path leaves the archive ("../x.xml", "/x.xml"), or it inflates
// past `max_inflated_bytes` (checked against the header and while inflating).
MxlRoot ExtractMxlRoot(std::string_view bytes, const std::string& name,
                       std::size_t max_inflated_bytes, std::vector<Warning>* warnings);

}  // namespace ph::scores
