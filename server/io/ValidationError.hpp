#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace dockpilot {

/// Bad input at the edge (a file, a request body). `pointer` is the JSON pointer (RFC 6901) of
/// the offending value ("" for the document itself: unreadable file, JSON syntax), `reason` says
/// why in words; what() is "<pointer>: <reason>", e.g. "/vehicle/L1: must be > 0".
///
/// Loaders throw it on the first problem found and produce nothing partial; the CLI prints
/// what() and exits non-zero, the daemon answers 400 with {pointer, message}.
class ValidationError : public std::runtime_error {
 public:
  ValidationError(std::string pointer, std::string reason)
      : std::runtime_error((pointer.empty() ? std::string("(document)") : pointer) + ": " + reason),
        pointer_(std::move(pointer)),
        reason_(std::move(reason)) {}

  const std::string& pointer() const { return pointer_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string pointer_;
  std::string reason_;
};

}  // namespace dockpilot
