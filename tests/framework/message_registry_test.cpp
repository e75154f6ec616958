// The MessageRegistry on its own: types found by name, by JSON schema and by ROS 2 type; a
// form registered again replaces the earlier one; two layouts under one name are an error
// naming both; a TETHER_MESSAGE_CODECS function that throws is an error, not a crash.
#include <gtest/gtest.h>

#include <string>

#include "tether/message_registry.hpp"

using namespace tether;

namespace regtest {
struct Alpha {
  int a = 0;
};
struct Beta {
  double b = 0;
};
struct Gamma {
  char c[3] = {};
};
struct Delta {
  long d = 0;
};
struct Other {
  double x[8] = {};
};
}  // namespace regtest

TETHER_MESSAGE_TYPE(regtest::Alpha, "RegTestAlpha")
TETHER_MESSAGE_TYPE(regtest::Beta, "RegTestBeta")
TETHER_MESSAGE_TYPE(regtest::Gamma, "RegTestGamma")
TETHER_MESSAGE_TYPE(regtest::Delta, "RegTestDelta")

namespace {

// A JSON form whose schema is `schema` and whose encoder writes `text`.
JsonCodec json_form(const std::string& schema, const std::string& text,
                    std::vector<std::string> reads = {}) {
  JsonCodec c;
  c.schema = [schema](const CodecOptions&) { return JsonSchema{schema, "jsonschema", "{}"}; };
  c.reads_schemas = std::move(reads);
  c.encode = [text](const Packet&, const CodecOptions&) { return text; };
  c.decode = [](std::string_view, int64_t stamp) {
    return Packet::of<regtest::Alpha>(std::make_shared<const regtest::Alpha>(), stamp);
  };
  return c;
}

Ros2Codec ros2_form(const std::string& ros_type, const std::string& bytes, bool encodes = true) {
  Ros2Codec c;
  c.ros_type = ros_type;
  c.definition = "int32 a\n";
  if (encodes)
    c.encode = [bytes](const Packet&, const Ros2Header&, const CodecOptions&) { return bytes; };
  c.decode = [](std::string_view, Ros2Header*) { return Packet(); };
  return c;
}

std::string encoded(const MessageType* t) {
  return t->json->encode(Packet::of(std::make_shared<const regtest::Alpha>(), 0), {});
}

}  // namespace

// Registered at load by this test program, as a plugin's would be: one that works and one
// that throws (which must not end the process before main).
TETHER_MESSAGE_CODECS(register_regtest_delta) {
  registry.add_json<regtest::Delta>(json_form("regtest.Delta", "{\"d\":0}"));
}
TETHER_MESSAGE_CODECS(register_regtest_throwing) {
  registry.add_json<regtest::Gamma>(json_form("regtest.Gamma", "{}"));
  throw std::runtime_error("no schema for Gamma");
}

TEST(MessageRegistry, TetherMessageCodecsRegisterAtLoadAndAThrowIsAnError) {
  MessageRegistry& g = MessageRegistry::global();
  const MessageType* d = g.find("RegTestDelta");
  ASSERT_NE(d, nullptr);
  ASSERT_TRUE(d->json);
  EXPECT_EQ(d->json->schema({}).name, "regtest.Delta");
  EXPECT_EQ(d->layout, layout_of<regtest::Delta>());
  const std::vector<std::string> errors = g.take_errors();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "message codecs register_regtest_throwing failed to register: no schema for Gamma");
  EXPECT_TRUE(g.take_errors().empty());  // taken once
}

TEST(MessageRegistry, RunRegistrationTurnsAnyThrowIntoAnError) {
  MessageRegistry r;
  EXPECT_TRUE(r.run_registration("throws_int", [](MessageRegistry&) { throw 42; }));
  EXPECT_TRUE(r.run_registration("throws_logic", [](MessageRegistry& reg) {
    reg.add_json<regtest::Alpha>(json_form("regtest.Alpha", "kept"));
    throw std::logic_error("half done");
  }));
  const std::vector<std::string> errors = r.take_errors();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], "message codecs throws_int failed to register: it threw something that "
                       "is not a std::exception");
  EXPECT_EQ(errors[1], "message codecs throws_logic failed to register: half done");
  // What it registered before throwing stays usable.
  ASSERT_NE(r.find("RegTestAlpha"), nullptr);
  EXPECT_EQ(encoded(r.find("RegTestAlpha")), "kept");
}

TEST(MessageRegistry, ListsTypesByForm) {
  MessageRegistry r;
  r.add_json<regtest::Beta>(json_form("regtest.Beta", "b"));
  r.add_json<regtest::Alpha>(json_form("regtest.Alpha", "a"));
  r.add_ros2<regtest::Gamma>(ros2_form("pkg/msg/Gamma", "g"));
  r.declare<regtest::Delta>();
  EXPECT_EQ(r.names(), (std::vector<std::string>{"RegTestAlpha", "RegTestBeta", "RegTestDelta",
                                                 "RegTestGamma"}));
  EXPECT_EQ(r.json_types(), (std::vector<std::string>{"RegTestAlpha", "RegTestBeta"}));
  EXPECT_EQ(r.ros2_types(), (std::vector<std::string>{"RegTestGamma"}));
  EXPECT_EQ(r.find("RegTestEpsilon"), nullptr);
  ASSERT_NE(r.find("RegTestDelta"), nullptr);
  EXPECT_FALSE(r.find("RegTestDelta")->json);
}

TEST(MessageRegistry, FindBySchemaPrefersTheTypeThatReadsItWhateverTheOrder) {
  MessageRegistry r;
  // Beta writes regtest.Shared, Gamma (registered later) names it among those it reads.
  r.add_json<regtest::Alpha>(json_form("regtest.Alpha", "a"));
  r.add_json<regtest::Beta>(json_form("regtest.Shared", "b"));
  r.add_json<regtest::Gamma>(json_form("regtest.Gamma", "g", {"regtest.Shared", "regtest.Old"}));
  // A schema that needs options it was not given is skipped, not a crash.
  JsonCodec needs_options = json_form("regtest.Delta", "d");
  needs_options.schema = [](const CodecOptions& o) -> JsonSchema {
    if (!o.count("variant")) throw CodecError("option 'variant' is required");
    return {"regtest.Delta." + o.at("variant"), "jsonschema", "{}"};
  };
  r.add_json<regtest::Delta>(std::move(needs_options));

  auto name_of = [&](const char* schema) {
    const MessageType* t = r.find_by_schema(schema);
    return t ? t->name : std::string("(none)");
  };
  EXPECT_EQ(name_of("regtest.Alpha"), "RegTestAlpha");
  EXPECT_EQ(name_of("regtest.Gamma"), "RegTestGamma");
  EXPECT_EQ(name_of("regtest.Old"), "RegTestGamma");
  EXPECT_EQ(name_of("regtest.Shared"), "RegTestGamma");
  EXPECT_EQ(name_of("regtest.Delta.x"), "(none)");
  EXPECT_EQ(name_of("regtest.Unknown"), "(none)");
}

TEST(MessageRegistry, ARegisteredFormReplacesTheEarlierOneOfTheSameKind) {
  MessageRegistry r;
  r.add_json<regtest::Alpha>(json_form("regtest.Alpha", "first"));
  r.add_json<regtest::Alpha>(json_form("regtest.Alpha2", "second"));
  const MessageType* a = r.find("RegTestAlpha");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(encoded(a), "second");
  EXPECT_EQ(a->json->schema({}).name, "regtest.Alpha2");
  EXPECT_EQ(r.find_by_schema("regtest.Alpha"), nullptr);  // the replaced schema is gone

  // ROS 2 forms are kept per ROS type: one of the same type replaces, another is added.
  r.add_ros2<regtest::Beta>(ros2_form("pkg/msg/In", "", false));  // read only
  r.add_ros2<regtest::Beta>(ros2_form("pkg/msg/A", "a1"));
  r.add_ros2<regtest::Beta>(ros2_form("pkg/msg/A", "a2"));
  const MessageType* b = r.find("RegTestBeta");
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(b->ros2.size(), 2u);
  EXPECT_EQ(b->ros2[0].ros_type, "pkg/msg/In");
  ASSERT_NE(b->ros2_form("pkg/msg/A"), nullptr);
  const Packet p = Packet::of(std::make_shared<const regtest::Beta>(), 0);
  EXPECT_EQ(b->ros2_form("pkg/msg/A")->encode(p, {}, {}), "a2");
  EXPECT_EQ(b->ros2_form("pkg/msg/Missing"), nullptr);
  // The default form to send is the first that encodes, not the read-only one.
  ASSERT_NE(b->default_ros2_out(), nullptr);
  EXPECT_EQ(b->default_ros2_out()->ros_type, "pkg/msg/A");

  // One ROS type read as two tether types: both found, in registration order.
  r.add_ros2<regtest::Gamma>(ros2_form("pkg/msg/A", "g"));
  const auto forms = r.find_ros2("pkg/msg/A");
  ASSERT_EQ(forms.size(), 2u);
  EXPECT_EQ(forms[0].first->name, "RegTestBeta");
  EXPECT_EQ(forms[1].first->name, "RegTestGamma");
  EXPECT_TRUE(r.find_ros2("pkg/msg/Nothing").empty());
  EXPECT_TRUE(r.take_errors().empty());
}

TEST(MessageRegistry, AnotherLayoutUnderANameIsAnErrorNamingBothAndChangesNothing) {
  MessageRegistry r;
  r.set_loading_file("/plugins/libfirst.so");
  r.add_json<regtest::Alpha>(json_form("regtest.Alpha", "mine"));
  r.set_loading_file("/plugins/libsecond.so");
  const MessageLayout other = layout_of<regtest::Other>();
  r.add_json("RegTestAlpha", other, json_form("regtest.Other", "theirs"));
  r.add_ros2("RegTestAlpha", other, ros2_form("pkg/msg/Other", "x"));
  r.set_loading_file("(built-in)");
  const std::vector<std::string> errors = r.take_errors();
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("message type 'RegTestAlpha' is registered by /plugins/libfirst.so as "
                           "regtest::Alpha (4 bytes, align 4) and by /plugins/libsecond.so as "
                           "regtest::Other (64 bytes, align 8)"),
            std::string::npos)
      << errors[0];
  const MessageType* a = r.find("RegTestAlpha");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->layout, layout_of<regtest::Alpha>());
  EXPECT_EQ(a->registered_by, "/plugins/libfirst.so");
  EXPECT_EQ(encoded(a), "mine");
  EXPECT_TRUE(a->ros2.empty());
  // The same layout again is no conflict.
  r.declare<regtest::Alpha>();
  EXPECT_TRUE(r.take_errors().empty());
}
