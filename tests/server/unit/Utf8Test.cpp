#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "daemon/HttpTypes.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/Utf8.hpp"

using namespace dockpilot::server;
using nlohmann::json;

TEST(Utf8, WellFormedSequencesPassAndEveryIllFormedKindIsFound) {
  EXPECT_TRUE(is_valid_utf8(""));
  EXPECT_TRUE(is_valid_utf8("plain ascii"));
  EXPECT_TRUE(
      is_valid_utf8("B\xC3\xA4"
                    "ckerei \xE2\x82\xAC \xF0\x9F\x9A\x9A"));  // ä € 🚚
  EXPECT_EQ(invalid_utf8_offset("ab\xFF"), 2u);
  EXPECT_EQ(invalid_utf8_offset("\xC3"), 0u);              // truncated
  EXPECT_EQ(invalid_utf8_offset("x\xC0\xAF"), 1u);         // overlong '/'
  EXPECT_EQ(invalid_utf8_offset("\xE0\x80\xAF"), 0u);      // overlong, 3 bytes
  EXPECT_EQ(invalid_utf8_offset("\xED\xA0\x80"), 0u);      // surrogate U+D800
  EXPECT_EQ(invalid_utf8_offset("\xF4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(invalid_utf8_offset("ok\xE2\x82"), 2u);        // truncated at the end
  EXPECT_EQ(invalid_utf8_offset("\xE2\x28\xA1"), 0u);      // bad continuation
}

TEST(Utf8, LogTextEscapesBadBytesAndControlCharacters) {
  EXPECT_EQ(log_safe("GET /api/\xFF\xFE"), "GET /api/\\xff\\xfe");
  EXPECT_EQ(log_safe("a\nforged line"), "a\\x0aforged line");
  EXPECT_EQ(log_safe("\xC3\xA4"), "\xC3\xA4");
  EXPECT_TRUE(is_valid_utf8(log_safe("\xC3\x28\xFF\x80")));
}

TEST(Utf8, DumpNeverThrowsAndReplacesBadBytes) {
  json j{{"message", std::string("no such resource: /api/\xFF")}};
  EXPECT_THROW((void)j.dump(), json::type_error);  // why dump_json exists
  const std::string text = dump_json(j);
  EXPECT_TRUE(is_valid_utf8(text));
  EXPECT_EQ(json::parse(text)["message"], "no such resource: /api/\xEF\xBF\xBD");
  // error_response is built on it: the error body of a bad path is itself valid JSON.
  Response r = error_response(404, "not_found", std::string("no such resource: \xFF\xFE"));
  EXPECT_TRUE(is_valid_utf8(r.body));
  EXPECT_EQ(json::parse(r.body)["status"], 404);
}

namespace {
ApiError refusal(const std::string& body) {
  try {
    (void)parse_json_body(body);
  } catch (const ApiError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << body;
  return {};
}
}  // namespace

TEST(Utf8, BodyWithBadBytesIsRefusedWithThePointerOfTheValueOrKey) {
  ApiError v = refusal("{\"name\": \"dock \xFF\", \"x\": 1}");
  EXPECT_EQ(v.status, 400);
  EXPECT_EQ(v.code, "invalid_utf8");
  EXPECT_EQ(v.pointer, "/name");
  EXPECT_TRUE(is_valid_utf8(v.message)) << v.message;
  EXPECT_NE(v.message.find("0xFF"), std::string::npos) << v.message;

  ApiError nested = refusal("{\"slots\": [{\"id\": \"A\"}, {\"id\": \"\xC3\"}]}");
  EXPECT_EQ(nested.pointer, "/slots/1/id");
  ApiError key = refusal("{\"initial\": {\"x\": 1, \"b\xFE\": 2}}");
  EXPECT_EQ(key.pointer, "/initial");
  EXPECT_NE(key.message.find("key"), std::string::npos) << key.message;
  ApiError bare = refusal("\xFF");
  EXPECT_EQ(bare.pointer, "/");
  // Outside strings, too (a raw byte where a value belongs).
  EXPECT_EQ(refusal("{\"seed\": \xFF}").pointer, "/seed");
  // Valid UTF-8 in strings is data, not an error.
  EXPECT_EQ(parse_json_body("{\"name\": \"B\xC3\xA4\"}")["name"], "B\xC3\xA4");
}
