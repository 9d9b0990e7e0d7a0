#include "daemon/SchemaValidator.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#define VALIJSON_USE_EXCEPTIONS 1
#include <nlohmann/json.hpp>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "daemon/HttpTypes.hpp"
#include "daemon/JsonUtil.hpp"

namespace dockpilot::server {

namespace fs = std::filesystem;

static nlohmann::json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

SchemaValidator::SchemaValidator(const std::string& dir, const std::vector<std::string>& names)
    : dir_(dir) {
  for (const auto& name : names) {
    const fs::path file = fs::path(dir) / (name + ".schema.json");
    try {
      nlohmann::json doc = read_json_file(file);
      auto schema = std::make_unique<valijson::Schema>();
      valijson::SchemaParser parser;
      valijson::adapters::NlohmannJsonAdapter adapter(doc);
      auto fetch = [this](const std::string& uri) -> const nlohmann::json* {
        std::string f = uri.substr(0, uri.find('#'));
        f = fs::path(f).filename().string();
        return new nlohmann::json(read_json_file(fs::path(dir_) / f));
      };
      auto release = [](const nlohmann::json* d) { delete d; };
      parser.populateSchema(adapter, *schema, fetch, release);
      schemas_[name] = std::move(schema);
    } catch (const std::exception& ex) {
      throw std::runtime_error("schema " + file.string() + ": " + ex.what());
    }
  }
}

SchemaValidator::~SchemaValidator() = default;

std::vector<std::string> SchemaValidator::names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : schemas_) out.push_back(k);
  return out;
}

std::string context_to_pointer(const std::vector<std::string>& context) {
  std::string p;
  for (const auto& c : context) {
    if (c == "<root>") continue;
    std::string key = c;
    if (key.size() >= 2 && key.front() == '[' && key.back() == ']')
      key = key.substr(1, key.size() - 2);
    p = pointer_child(p, key);
  }
  return p.empty() ? "/" : p;
}

void SchemaValidator::validate(const std::string& name, const nlohmann::json& doc) const {
  const auto& schema = *schemas_.at(name);
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(doc);
  if (validator.validate(schema, adapter, &results)) return;
  // The deepest error names the field itself; shallower ones only say "property X failed".
  valijson::ValidationResults::Error best;
  bool have = false;
  valijson::ValidationResults::Error err;
  while (results.popError(err)) {
    if (!have || err.context.size() > best.context.size()) {
      best = err;
      have = true;
    }
  }
  throw ApiError{422, "schema_violation", have ? best.description : "does not match the schema",
                 have ? context_to_pointer(best.context) : "/"};
}

}  // namespace dockpilot::server
