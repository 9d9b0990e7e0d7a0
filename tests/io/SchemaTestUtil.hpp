#pragma once
// Validates documents against the repository's JSON Schemas with valijson (draft 7), so tests
// check that the schemas in api/schemas/ describe what the code reads and writes.

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace dockpilot::test {

inline nlohmann::json load_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

class SchemaChecker {
 public:
  explicit SchemaChecker(const std::string& schema_path) : schema_json_(load_json(schema_path)) {
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(schema_json_);
    parser.populateSchema(adapter, schema_);
  }
  /// Empty when valid, otherwise the first few errors (path: description).
  std::string errors(const nlohmann::json& doc) const {
    valijson::Validator validator;
    valijson::ValidationResults results;
    valijson::adapters::NlohmannJsonAdapter adapter(doc);
    if (validator.validate(schema_, adapter, &results)) return {};
    std::ostringstream out;
    valijson::ValidationResults::Error e;
    int n = 0;
    while (results.popError(e) && n++ < 8) {
      std::string ctx;
      for (const auto& c : e.context) ctx += c;
      out << ctx << ": " << e.description << "\n";
    }
    return out.str().empty() ? "invalid" : out.str();
  }
  bool valid(const nlohmann::json& doc) const { return errors(doc).empty(); }

 private:
  nlohmann::json schema_json_;
  valijson::Schema schema_;
};

}  // namespace dockpilot::test
