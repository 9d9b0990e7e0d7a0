#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace valijson {
class Schema;
}

namespace dockpilot::server {

/// Every api/schemas/NAME.schema.json, compiled once at start-up with valijson; references to
/// sibling files ("vehicle.schema.json#/...") are resolved in the same directory.
class SchemaValidator {
 public:
  /// Compiles dir/NAME.schema.json for each of `names` (other files there are not the daemon's
  /// business). Throws std::runtime_error naming the file when one is missing or does not
  /// compile.
  SchemaValidator(const std::string& dir, const std::vector<std::string>& names);
  ~SchemaValidator();

  bool has(const std::string& name) const { return schemas_.count(name) > 0; }
  std::vector<std::string> names() const;

  /// Throws ApiError 422 naming the deepest failing field (JSON pointer) and why. Throws
  /// std::out_of_range for an unknown schema name (a programming error).
  void validate(const std::string& name, const nlohmann::json& doc) const;

 private:
  std::string dir_;
  std::map<std::string, std::unique_ptr<valijson::Schema>> schemas_;
};

/// valijson context ["<root>", "[vehicle]", "[0]"] -> "/vehicle/0".
std::string context_to_pointer(const std::vector<std::string>& context);

}  // namespace dockpilot::server
