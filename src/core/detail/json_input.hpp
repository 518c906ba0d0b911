#pragma once
// Private: the one JSON reader of the library's loaders (GeoJSON, IMDF, topological maps, truth
// files, parse results, corpora). nlohmann's parser itself is not recursive, but a document
// nested thousands of levels deep is (copying or walking it overflows the stack), and a string
// of megabytes is no name: both are refused while parsing, with the library's typed errors.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <string_view>

#include "qaview/core/progress.hpp"

namespace qaview::detail {

/// Bounds of a JSON document read from a file or a request.
struct JsonLimits {
  int max_depth = 64;                          ///< nesting of arrays and objects (the top level is 1)
  std::size_t max_string_bytes = 1024 * 1024;  ///< any string value or object key, bytes
};

/// Parses `text` (named `file` in errors). Throws FormatError(file, "byte N", "invalid JSON: ...")
/// for a syntax error, FormatError(file, "nesting", ...) for a document nested deeper than
/// limits.max_depth, FormatError(file, "string", ...) for a string or key longer than
/// limits.max_string_bytes; Cancelled when `progress` is cancelled (checked every few thousand
/// values, so that a document of hundreds of megabytes stops within a fraction of a second).
nlohmann::json parse_json(std::string_view text, const std::string& file, const JsonLimits& limits = {},
                          const Progress& progress = {});

}  // namespace qaview::detail
