#include "io/JsonReader.hpp"
#include "io/JsonTextError.hpp"

#include <gtest/gtest.h>

namespace dockpilot::io {
namespace {

using nlohmann::json;

ValidationError parse_error_of(const std::string& text) {
  try {
    (void)parse_json_text(text);
  } catch (const ValidationError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << text;
  return ValidationError("?", "?");
}

TEST(JsonReader, SyntaxErrorsNameTheFieldBeingRead) {
  auto e = parse_error_of(R"({"vehicle": {"L1": NaN, "L2": 3.6}})");
  EXPECT_EQ(e.pointer(), "/vehicle/L1");
  EXPECT_NE(e.reason().find("NaN and Infinity are not JSON"), std::string::npos) << e.what();

  e = parse_error_of(R"({"a": [1, 2, Infinity]})");
  EXPECT_EQ(e.pointer(), "/a/2");

  e = parse_error_of(R"({"a": {"b": [0, {"c": 1e400}]}})");
  EXPECT_EQ(e.pointer(), "/a/b/1/c");
  EXPECT_NE(e.reason().find("overflow"), std::string::npos) << e.what();

  e = parse_error_of(R"({"speed": -1.0, "speed": 1.0})");
  EXPECT_EQ(e.pointer(), "/speed");
  EXPECT_EQ(e.reason(), "duplicate key");

  e = parse_error_of(R"({"a": 1,)");
  EXPECT_NE(e.reason().find("invalid JSON"), std::string::npos);
  EXPECT_EQ(std::string(parse_error_of("").what()).rfind("(document): invalid JSON", 0), 0u);
}

TEST(JsonReader, ABadByteIsNamedWhereItStandsEvenAfterADuplicateKey) {
  // The duplicate comes first in the text, but the encoding is checked first: the error names
  // the byte's value, not the duplicate key.
  const std::string text = "{\"a\": 1, \"a\": 2, \"b\": {\"c\": \"x\xFFy\"}}";
  try {
    (void)parse_json_text(text);
    ADD_FAILURE() << "no error";
  } catch (const JsonTextError& e) {
    EXPECT_EQ(e.kind(), JsonTextError::Kind::Encoding);
    EXPECT_EQ(e.pointer(), "/b/c");
    EXPECT_NE(e.reason().find("0xFF"), std::string::npos) << e.what();
  }
}

TEST(JsonReader, ParsesLikeTheDomParser) {
  const std::string text = R"({"a": [1, -2, 3.5, true, null, "x", {"b": []}], "c": {}})";
  EXPECT_EQ(parse_json_text(text), json::parse(text));
  EXPECT_EQ(parse_json_text("[[1], [2, [3]]]"), json::parse("[[1], [2, [3]]]"));
  EXPECT_EQ(parse_json_text("42"), json(42));
}

TEST(JsonReader, PointerTokensAreEscaped) {
  EXPECT_EQ(pointer_join("/x", "a/b~c"), "/x/a~1b~0c");
  EXPECT_EQ(pointer_join("", std::size_t{3}), "/3");
}

TEST(JsonReader, ObjectReaderChecksTypesRangesAndUnknownFields) {
  const json j = json::parse(
      R"({"L1": -9, "name": 3, "ok": 2.5, "flag": "yes", "n": 1.5, "m": -2, "kind": "x",
          "arr": [1, 2], "typo": 1})");
  ObjectReader r(j, "/vehicle");
  auto expect = [](auto&& f, const std::string& ptr, const std::string& reason_part) {
    try {
      f();
      ADD_FAILURE() << "expected an error at " << ptr;
    } catch (const ValidationError& e) {
      EXPECT_EQ(e.pointer(), ptr);
      EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
    }
  };
  expect([&] { r.number("L1", NumberRange::positive(100, "m")); }, "/vehicle/L1",
         "must be > 0 m (got -9 m)");
  expect([&] { r.number("missing", NumberRange::any()); }, "/vehicle/missing",
         "required field is missing");
  expect([&] { r.number("name", NumberRange::between(0, 1)); }, "/vehicle/name",
         "must be in [0, 1]");
  expect([&] { r.string("name"); }, "/vehicle/name", "must be a string, got number");
  expect([&] { r.boolean_or("flag", false); }, "/vehicle/flag", "must be a boolean, got string");
  expect([&] { r.uint_or("n", 0); }, "/vehicle/n", "must be an integer");
  expect([&] { r.uint_or("m", 0); }, "/vehicle/m", "must be >= 0");
  expect(
      [&] {
        r.choice("kind", {"a", "b"});
      },
      "/vehicle/kind", "unknown value \"x\" (expected one of \"a\", \"b\")");
  expect([&] { r.number_array("arr", 3, NumberRange::any()); }, "/vehicle/arr",
         "exactly 3 numbers, got 2");
  expect([&] { r.object("ok"); }, "/vehicle/ok", "must be an object, got number");
  EXPECT_DOUBLE_EQ(r.number("ok", NumberRange::positive()), 2.5);
  EXPECT_DOUBLE_EQ(r.number_or("absent", 7.0, NumberRange::positive()), 7.0);
  // Everything but "typo" has been read by now.
  expect([&] { r.finish(); }, "/vehicle/typo", "unknown field");
  EXPECT_THROW(ObjectReader(json::array(), "/x"), ValidationError);
}

TEST(JsonReader, CheckNumberRejectsBooleansAndHugeValues) {
  EXPECT_THROW(check_number(json(true), "/b", NumberRange::any()), ValidationError);
  EXPECT_THROW(check_number(json(1e300), "/b", NumberRange::any()), ValidationError);
  EXPECT_DOUBLE_EQ(check_number(json(-3), "/b", NumberRange::any()), -3.0);
  EXPECT_THROW(check_number(json(0.0), "/b", NumberRange::positive()), ValidationError);
  EXPECT_NO_THROW(check_number(json(0.0), "/b", NumberRange::non_negative()));
}

TEST(JsonReader, UnreadableFileIsAnInputError) {
  try {
    (void)read_json_file("/nonexistent/dir/file.json");
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "");
    EXPECT_NE(e.reason().find("cannot read"), std::string::npos);
  }
}

}  // namespace
}  // namespace dockpilot::io
