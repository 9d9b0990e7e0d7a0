#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "daemon/Foxglove.hpp"
#include "daemon/JsonUtil.hpp"
#include "daemon/SchemaValidator.hpp"
#include "daemon/ServerContext.hpp"

using namespace dockpilot::server;
using nlohmann::json;

static ApiError error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ApiError& e) {
    return e;
  }
  return ApiError{0, "", "", ""};
}

TEST(JsonBody, MalformedIs400OverflowIs422WithPointer) {
  EXPECT_EQ(error_of([] { parse_json_body("{\"a\": "); }).status, 400);
  EXPECT_EQ(error_of([] { parse_json_body("NaN"); }).status, 400);
  auto e = error_of([] { parse_json_body(R"({"a": {"b": [1, 2, -1e400]}})"); });
  EXPECT_EQ(e.status, 422);
  EXPECT_EQ(e.pointer, "/a/b/2");
  auto k = error_of([] { parse_json_body(R"({"x/y": 1e999})"); });
  EXPECT_EQ(k.pointer, "/x~1y");
  EXPECT_EQ(parse_json_body(R"({"a": 1.5})")["a"], 1.5);
}

TEST(JsonBody, DuplicateKeyIs400WithThePointerOfTheKey) {
  auto e = error_of([] { parse_json_body(R"({"plan_id": "a", "plan_id": "b"})"); });
  EXPECT_EQ(e.status, 400);
  EXPECT_EQ(e.code, "duplicate_key");
  EXPECT_EQ(e.pointer, "/plan_id");
  e = error_of([] { parse_json_body(R"({"a": [{"k": 1}, {"k": 1, "k": 1}]})"); });
  EXPECT_EQ(e.pointer, "/a/1/k");
  // Equal keys in different objects are no duplicates.
  EXPECT_EQ(parse_json_body(R"({"a": {"k": 1}, "b": {"k": 2}})")["b"]["k"], 2);
}

static const std::string kSchemas = std::string(DOCKPILOT_SOURCE_DIR) + "/api/schemas";

TEST(Schemas, AllCompileAndNameTheDeepestField) {
  SchemaValidator v(kSchemas,
                    {"vehicle", "plan_request", "run_request", "dynamic_objects", "telemetry_state",
                     "telemetry_event", "error", "trailer_state", "scenario"});
  for (const char* n : {"vehicle", "plan_request", "run_request", "dynamic_objects",
                        "telemetry_state", "telemetry_event", "error", "trailer_state"})
    EXPECT_TRUE(v.has(n)) << n;
  json veh = {{"L1", 9.0},
              {"L2", 3.6},
              {"H", 0.6},
              {"alpha_max", 0.68},
              {"alpha_rate_max", 0.6},
              {"gamma_max", 0.78},
              {"truck", {{"length", 6.0}, {"width", 2.55}, {"rear_overhang", 1.0}}},
              {"trailer", {{"length", 13.6}, {"width", 2.55}, {"rear_overhang", 3.1}}}};
  EXPECT_NO_THROW(v.validate("vehicle", veh));
  auto bad = veh;
  bad["trailer"]["width"] = -2.0;
  auto e = error_of([&] { v.validate("vehicle", bad); });
  EXPECT_EQ(e.status, 422);
  EXPECT_EQ(e.pointer, "/trailer/width");
  bad = veh;
  bad["L2"] = "long";
  EXPECT_EQ(error_of([&] { v.validate("vehicle", bad); }).pointer, "/L2");
  // Cross-file reference (plan_request -> trailer_state).
  json pr = {{"scenario_id", "x"}, {"start", {{"beta", 0}, {"delta", 0}, {"x", 1}, {"y", "no"}}}};
  EXPECT_EQ(error_of([&] { v.validate("plan_request", pr); }).pointer, "/start/y");
  EXPECT_EQ(error_of([&] { v.validate("plan_request", json{{"planner", "iam"}}); }).status, 422);
  EXPECT_NO_THROW(v.validate("plan_request", json{{"scenario_id", "x"}, {"planner", "direct"}}));
}

TEST(Foxglove, MessageDataLayoutAndSubscriptions) {
  std::string m = foxglove::message_data(0x01020304u, 0x1122334455667788ull, "{}");
  ASSERT_EQ(m.size(), 15u);
  EXPECT_EQ(static_cast<unsigned char>(m[0]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(m[1]), 0x04);  // little endian
  EXPECT_EQ(static_cast<unsigned char>(m[4]), 0x01);
  EXPECT_EQ(static_cast<unsigned char>(m[5]), 0x88);
  EXPECT_EQ(static_cast<unsigned char>(m[12]), 0x11);
  EXPECT_EQ(m.substr(13), "{}");
  std::map<std::uint32_t, Channel> subs;
  EXPECT_FALSE(foxglove::apply_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":8,"channelId":2}]})",
      subs));
  EXPECT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[7], Channel::State);
  EXPECT_TRUE(foxglove::apply_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":42}]})", subs));
  EXPECT_FALSE(
      foxglove::apply_client_message(R"({"op":"unsubscribe","subscriptionIds":[7]})", subs));
  EXPECT_EQ(subs.count(7), 0u);
  EXPECT_TRUE(foxglove::apply_client_message("not json", subs));
  auto adv = json::parse(foxglove::advertise("{}", "{}"));
  EXPECT_EQ(adv["op"], "advertise");
  EXPECT_EQ(adv["channels"].size(), 2u);
}

TEST(WebSocketAuth, SubprotocolTokenAndRedaction) {
  EXPECT_EQ(token_from_subprotocols("dockpilot.telemetry.v1, bearer.abc"), "abc");
  EXPECT_EQ(token_from_subprotocols("foxglove.websocket.v1"), "");
  EXPECT_TRUE(offers_subprotocol("a, foxglove.websocket.v1", "foxglove.websocket.v1"));
  EXPECT_EQ(redact_target("/api/v1/telemetry?x=1&token=secret"), "/api/v1/telemetry?x=1&token=***");
}
