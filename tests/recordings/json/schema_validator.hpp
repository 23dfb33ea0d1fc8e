// The published session schema through a real validator (valijson), for the recordings tests.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

namespace pav::test {

inline nlohmann::json sessionSchemaJson() {
  std::ifstream in(PAV_SOURCE_DIR "/assets/schema/session-v1.schema.json");
  return nlohmann::json::parse(in);
}

struct SchemaValidator {
  valijson::Schema schema;
  SchemaValidator() {
    const auto doc = sessionSchemaJson();
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(doc), schema);
  }
  /// Empty when j is valid; else one line per error with its place.
  std::string errors(const nlohmann::json& j) const {
    valijson::Validator validator;
    valijson::ValidationResults results;
    if (validator.validate(schema, valijson::adapters::NlohmannJsonAdapter(j), &results)) return {};
    std::string out;
    valijson::ValidationResults::Error e;
    while (results.popError(e)) {
      for (const auto& p : e.context) out.append(p);
      out.append(": ").append(e.description).append("\n");
    }
    return out;
  }
};

}  // namespace pav::test
