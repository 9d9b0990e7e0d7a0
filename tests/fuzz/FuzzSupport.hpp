#pragma once
// Shared by the libFuzzer targets: a finding is a crash, so an exception outside a target's
// documented contract aborts with its type and message (libFuzzer then keeps the input).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

namespace dockpilot::fuzz {

[[noreturn]] inline void unexpected(const char* where, const std::exception& e) {
  std::fprintf(stderr, "%s: unexpected %s: %s\n", where, typeid(e).name(), e.what());
  std::abort();
}

[[noreturn]] inline void unexpected(const char* where) {
  std::fprintf(stderr, "%s: unexpected non-standard exception\n", where);
  std::abort();
}

[[noreturn]] inline void failed(const char* where, const std::string& why) {
  std::fprintf(stderr, "%s: %s\n", where, why.c_str());
  std::abort();
}

}  // namespace dockpilot::fuzz
