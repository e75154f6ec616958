// The Foxglove protocol's pieces as tether writes and reads them (lib/foxglove_protocol).
#include <gtest/gtest.h>

#include "foxglove_protocol.hpp"

using namespace tether::live;
using nlohmann::json;

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionStampPayloadLittleEndian) {
  const std::string f = message_data(0x01020304, 0x1122334455667788ull, "{}");
  ASSERT_EQ(f.size(), 1u + 4 + 8 + 2);
  EXPECT_EQ(f[0], 0x01);
  EXPECT_EQ(static_cast<uint8_t>(f[1]), 0x04);
  EXPECT_EQ(static_cast<uint8_t>(f[4]), 0x01);
  EXPECT_EQ(static_cast<uint8_t>(f[5]), 0x88);
  EXPECT_EQ(static_cast<uint8_t>(f[12]), 0x11);
  EXPECT_EQ(f.substr(13), "{}");
  const std::string t = time_message(5);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], 0x02);
  EXPECT_EQ(t[1], 5);
}

TEST(FoxgloveProtocol, ParametersCarryTheirTypes) {
  EXPECT_EQ(parameter("kf.q", std::vector<double>{1, 2}),
            json({{"name", "kf.q"}, {"value", {1.0, 2.0}}, {"type", "float64_array"}}));
  EXPECT_EQ(parameter("a.b", 2.0), json({{"name", "a.b"}, {"value", 2.0}, {"type", "float64"}}));
  EXPECT_EQ(parameter("a.n", int64_t{3}), json({{"name", "a.n"}, {"value", 3}}));
  EXPECT_EQ(parameter("a.s", std::string("x")), json({{"name", "a.s"}, {"value", "x"}}));
  EXPECT_EQ(parameter("a.f", true), json({{"name", "a.f"}, {"value", true}}));
  // JSON has no NaN: written as the recorder writes it, without the float64 claim.
  EXPECT_EQ(parameter("a.x", std::nan("")), json({{"name", "a.x"}, {"value", "NaN"}}));
}

TEST(FoxgloveProtocol, ClientValuesBecomeGraphFileValues) {
  tether::ConfigValue v;
  EXPECT_EQ(config_from_json(json(3.5), v), "");
  double d = 0;
  EXPECT_TRUE(v.to_double(d));
  EXPECT_EQ(d, 3.5);
  EXPECT_EQ(config_from_json(json(7), v), "");
  int64_t i = 0;
  EXPECT_TRUE(v.to_int(i));
  EXPECT_EQ(i, 7);
  EXPECT_EQ(config_from_json(json({1, 2.5}), v), "");
  ASSERT_TRUE(v.is_list());
  EXPECT_EQ(v.items().size(), 2u);
  EXPECT_EQ(config_from_json(json("0.5"), v), "");  // a string types like a YAML scalar
  EXPECT_TRUE(v.to_double(d));
  EXPECT_NE(config_from_json(json(), v), "");
  EXPECT_NE(config_from_json(json({{"a", 1}}), v), "");
  EXPECT_NE(config_from_json(json({json({1})}), v), "");

  // Typed against a declaration exactly like a graph file.
  tether::ParamSpec ps;
  ps.name = "gain";
  ps.type = tether::ParamType::Double;
  ps.min = 0;
  ps.max = 1;
  tether::ParamValue out;
  ASSERT_EQ(config_from_json(json(2), v), "");
  EXPECT_EQ(ps.parse(v, out), "value 2 is out of range [0, 1]");
}

TEST(FoxgloveProtocol, ParameterNamesAreNodeDotParam) {
  std::string n, p;
  EXPECT_TRUE(split_parameter_name("kf.window_scale", n, p));
  EXPECT_EQ(n, "kf");
  EXPECT_EQ(p, "window_scale");
  EXPECT_FALSE(split_parameter_name("kf", n, p));
  EXPECT_FALSE(split_parameter_name(".x", n, p));
  EXPECT_FALSE(split_parameter_name("x.", n, p));
}

TEST(FoxgloveProtocol, AdvertiseAndServerInfoHaveTheSpecsFields) {
  Channel c;
  c.id = 4;
  c.topic = "/kf/target";
  c.schema_name = "tether.Target";
  c.schema = "{}";
  const json a = advertise({c});
  EXPECT_EQ(a["op"], "advertise");
  EXPECT_EQ(a["channels"][0],
            json({{"id", 4}, {"topic", "/kf/target"}, {"encoding", "json"},
                  {"schemaName", "tether.Target"}, {"schema", "{}"}, {"schemaEncoding", "jsonschema"}}));
  const json i = server_info("tether", {"parameters"}, "7", json::object());
  EXPECT_EQ(i["op"], "serverInfo");
  EXPECT_EQ(i["capabilities"], json({"parameters"}));
  EXPECT_EQ(i["sessionId"], "7");
  EXPECT_EQ(status(2, "bad", "id1"), json({{"op", "status"}, {"level", 2}, {"message", "bad"}, {"id", "id1"}}));
}
