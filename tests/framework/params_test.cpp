#include <gtest/gtest.h>

#include <cmath>

#include "tether/spec.hpp"

using namespace tether;

TEST(Params, SpecDeclaresTypesDefaultsRangesAndChoices) {
  Spec s;
  s.param("gain", 0.5, "P gain").range(0, 2);
  s.param("rounds", 3, "dilations").min(1);
  s.param("mode", "auto", "model pair").choices({"auto", "interior", "daylight"});
  s.param("on", true, "switch");
  s.param("q", std::vector<double>{1, 2}, "noise").min(0);
  s.param("device", "", "serial port").required();
  ASSERT_EQ(s.params().size(), 6u);
  const ParamSpec* gain = s.find_param("gain");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ(gain->type, ParamType::Double);
  EXPECT_EQ(gain->check(ParamValue{1.0}), "");
  EXPECT_EQ(gain->check(ParamValue{2.5}), "value 2.5 is out of range [0, 2]");
  EXPECT_NE(gain->check(ParamValue{std::nan("")}).find("finite"), std::string::npos);
  EXPECT_EQ(s.find_param("rounds")->check(ParamValue{int64_t{0}}), "value 0 is out of range (minimum 1)");
  EXPECT_EQ(s.find_param("mode")->check(ParamValue{std::string("night")}),
            "'night' is not one of: auto, interior, daylight");
  EXPECT_EQ(s.find_param("q")->check(ParamValue{std::vector<double>{1, -1}}),
            "element 2: value -1 is out of range (minimum 0)");
  EXPECT_TRUE(s.find_param("device")->required);
  EXPECT_EQ(s.find_param("missing"), nullptr);
}

TEST(Params, TypedReadsWidenIntsAndRejectWrongTypes) {
  Params p;
  p.set("n", int64_t{4});
  p.set("x", 1.5);
  p.set("name", std::string("cam"));
  p.set("list", std::vector<double>{1, 2});
  EXPECT_EQ(p.get<int>("n"), 4);
  EXPECT_DOUBLE_EQ(p.get<double>("n"), 4.0);
  EXPECT_DOUBLE_EQ(p.get<double>("x"), 1.5);
  EXPECT_EQ(p.get<std::string>("name"), "cam");
  EXPECT_EQ(p.get<std::vector<double>>("list").size(), 2u);
  EXPECT_THROW(p.get<std::string>("x"), std::bad_variant_access);
  EXPECT_THROW(p.get<double>("nope"), std::out_of_range);
  EXPECT_EQ(format_param(ParamValue{std::vector<double>{1, 2.5}}), "[1, 2.5]");
}

TEST(Params, StringListsReadYamlListsAndTheOlderCommaSeparatedString) {
  Spec s;
  std::vector<std::string> topics;
  s.param("topics", &topics, std::vector<std::string>{}, "topics").size(0, 3);
  const ParamSpec* p = s.find_param("topics");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->type, ParamType::StringList);
  EXPECT_STREQ(to_string(p->type), "list of strings");
  ParamValue v;
  EXPECT_EQ(p->parse(ConfigValue::parse_yaml("[/camera/image_raw, /person]"), v), "");
  EXPECT_EQ(std::get<std::vector<std::string>>(v),
            (std::vector<std::string>{"/camera/image_raw", "/person"}));
  EXPECT_EQ(p->parse(ConfigValue(" /a, ,/c "), v), "");  // the older form; an empty entry kept
  EXPECT_EQ(std::get<std::vector<std::string>>(v), (std::vector<std::string>{"/a", "", "/c"}));
  EXPECT_EQ(p->parse(ConfigValue(""), v), "");
  EXPECT_TRUE(std::get<std::vector<std::string>>(v).empty());
  EXPECT_EQ(p->parse(ConfigValue::parse_yaml("[a, b, c, d]"), v),
            "has 4 elements, expects from 0 to 3");
  EXPECT_EQ(p->parse(ConfigValue::parse_yaml("{a: 1}"), v),
            "expects list of strings such as [/camera, /person], got a map");
  EXPECT_NE(p->parse(ConfigValue::parse_yaml("[[a]]"), v).find("element 1"), std::string::npos);
  p->bind(ParamValue{std::vector<std::string>{"/x"}});
  EXPECT_EQ(topics, std::vector<std::string>{"/x"});
  EXPECT_EQ(format_param(ParamValue{std::vector<std::string>{"/a", "/b"}}), "[/a, /b]");

  std::map<std::string, ConfigValue> config{{"topics", ConfigValue::parse_yaml("[/p, /q]")}};
  Spec configured(&config);
  EXPECT_EQ(configured.config<std::vector<std::string>>("topics", {}),
            (std::vector<std::string>{"/p", "/q"}));
  EXPECT_EQ(configured.config<std::vector<std::string>>("other", {"d"}),
            std::vector<std::string>{"d"});
}

TEST(Ports, DeclarationOrderAndOptions) {
  struct Frame {};
  Spec s;
  Input<Any> in = s.input<Any>("in", "anything");
  Input<Any> hint = s.input<Any>("hint", "fed back").latest().optional();
  Output<Any> out = s.output_like(in, "out", "same type");
  EXPECT_EQ(in.index, 0);
  EXPECT_EQ(hint.index, 1);
  EXPECT_EQ(out.index, 0);
  EXPECT_EQ(s.inputs()[1].mode, InputMode::Latest);
  EXPECT_FALSE(s.inputs()[1].required);
  EXPECT_EQ(s.outputs()[0].same_as, 0);
  EXPECT_EQ(s.find_input("hint"), 1);
  EXPECT_EQ(s.find_output("in"), -1);
  EXPECT_FALSE(s.is_source());
}
