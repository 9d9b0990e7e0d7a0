#pragma once

#include <string>
#include <utility>

#include "io/ValidationError.hpp"

namespace dockpilot::io {

/// The ValidationError of parse_json_text: the text is no JSON document the edge takes, and
/// which rule it broke, so that an edge maps it without reading the words (the daemon's route
/// edge: 400 for Syntax, Encoding and DuplicateKey, 422 for Overflow; daemon/JsonUtil.hpp,
/// api_error_of). Every other ValidationError is a value that breaks a rule.
class JsonTextError : public ValidationError {
 public:
  enum class Kind {
    Syntax,        ///< not JSON text (RFC 8259), including NaN / Infinity literals
    Encoding,      ///< a byte that is not UTF-8 (RFC 8259 section 8.1)
    DuplicateKey,  ///< an object names a member twice
    Overflow,      ///< well-formed, but a number no double holds
  };

  JsonTextError(Kind kind, std::string pointer, std::string reason)
      : ValidationError(std::move(pointer), std::move(reason)), kind_(kind) {}

  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

}  // namespace dockpilot::io
