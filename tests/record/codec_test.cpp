// Message and image codecs: what a log holds for each framework type, exactly.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <tether/base64.hpp>
#include <tether/framework_messages.hpp>
#include <tether/json_messages.hpp>
#include <tether/json_schemas.hpp>

#include "packet_codec.hpp"
#include "record_test_nodes.hpp"

#include <algorithm>
#include <set>

using namespace tether::record;
using namespace tether::msgs;
using tether::CodecOptions;
using nlohmann::json;

TEST(Base64, MatchesRfc4648VectorsAndRejectsBadText) {
  const std::pair<std::string, std::string> v[] = {
      {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="},
      {"fooba", "Zm9vYmE="}, {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : v) {
    EXPECT_EQ(base64_encode(plain.data(), plain.size()), coded);
    EXPECT_EQ(base64_decode(coded), plain);
  }
  std::string all;
  for (int i = 0; i < 256; ++i) all += static_cast<char>(i);
  EXPECT_EQ(base64_decode(base64_encode(all.data(), all.size())), all);
  EXPECT_THROW(base64_decode("Zm9"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Zm*v"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Z=9v"), std::invalid_argument);
}

TEST(Schemas, CompressedImageIsFoxglovesOwnSchema) {
  const json s = json::parse(schema_text("foxglove.CompressedImage"));
  EXPECT_EQ(s["title"], "foxglove.CompressedImage");
  EXPECT_EQ(s["properties"]["data"]["contentEncoding"], "base64");
  EXPECT_EQ(s["required"], json({"timestamp", "frame_id", "data", "format"}));
  for (const std::string& type : recordable_types()) {
    const ChannelEncoding e = channel_encoding(type, {});
    EXPECT_EQ(json::parse(e.schema_text)["title"], e.schema_name) << type;
  }
}

// Ground truth is its own message: tether.GroundTruth holds it, tether.Target no longer does,
// and the JSON written is what each schema requires.
TEST(Schemas, GroundTruthHasItsOwnSchemaAndTargetLostItsTruth) {
  EXPECT_TRUE(is_recordable("GroundTruth"));
  EXPECT_EQ(channel_encoding("GroundTruth", {}).schema_name, "tether.GroundTruth");
  const json truth_schema = json::parse(schema_text("tether.GroundTruth"));
  const json target_schema = json::parse(schema_text("tether.Target"));
  EXPECT_FALSE(target_schema["properties"].contains("truth"));
  EXPECT_FALSE(target_schema["properties"].contains("has_truth"));
  tether::GroundTruth g;
  g.present = true;
  g.box = {1, 2, 3, 4};
  g.center = {2.5, 4};
  g.area = 7;
  g.frame = 12;
  const json gj = to_json(g, 5);
  const json tj = to_json(tether::Target{}, 5);
  EXPECT_FALSE(tj.contains("truth"));
  EXPECT_FALSE(tj.contains("has_truth"));
  for (const auto& [schema, j] : {std::pair{truth_schema, gj}, std::pair{target_schema, tj}}) {
    std::set<std::string> required, written, declared;
    for (const auto& k : schema["required"]) required.insert(k.get<std::string>());
    for (const auto& [k, v] : schema["properties"].items()) declared.insert(k);
    for (const auto& [k, v] : j.items()) written.insert(k);
    EXPECT_EQ(written, required) << schema["title"];
    EXPECT_EQ(written, declared) << schema["title"];
  }
  EXPECT_TRUE(rtest::same(ground_truth_from_json(gj), g));
  const tether::Packet p = decode_packet("GroundTruth", gj.dump(), 5);
  ASSERT_TRUE(p.is<tether::GroundTruth>());
  EXPECT_EQ(p.as<tether::GroundTruth>()->frame, 12);
  // A Target of a log written while it carried the truth still reads.
  json old = tj;
  old["truth"] = {{"x", 1}, {"y", 2}, {"width", 3}, {"height", 4}};
  old["has_truth"] = true;
  EXPECT_NO_THROW(target_from_json(old));
}

TEST(MessageCodec, EveryTypeRoundTripsBitExactThroughJsonText) {
  for (const rtest::Scripted& s : rtest::make_script(6)) {
    const std::string type = s.packet.type();
    const std::string bytes = encode_packet(s.packet, {{"image_format", "png"}});
    const tether::Packet back = decode_packet(type, bytes, s.stamp_ns);
    EXPECT_TRUE(rtest::same_packet(s.packet, back)) << type << ": " << bytes.substr(0, 300);
    EXPECT_EQ(back.stamp_ns, s.stamp_ns);
    EXPECT_EQ(time_from_json(json::parse(bytes)["timestamp"]), s.stamp_ns) << type;
  }
}

TEST(MessageCodec, NonFiniteNumbersAreStringsNotNull) {
  tether::VelocityCommand v{std::numeric_limits<double>::quiet_NaN(),
                            -std::numeric_limits<double>::infinity()};
  const json j = to_json(v, 5);
  EXPECT_EQ(j["linear"], "NaN");
  EXPECT_EQ(j["angular"], "-Infinity");
  EXPECT_TRUE(std::isnan(velocity_from_json(j).linear));
}

TEST(MessageCodec, OdometryIsFoxgloveOdometryWithAnExactTheta) {
  tether::OdometryPose o{1.5, -2, 0.1 + 0.2, 0.4, -0.05};
  const json j = to_json(o, 1'500'000'000);
  EXPECT_EQ(j["timestamp"], json({{"sec", 1}, {"nsec", 500'000'000}}));
  EXPECT_NEAR(2 * std::atan2(j["pose"]["orientation"]["z"].get<double>(),
                             j["pose"]["orientation"]["w"].get<double>()),
              o.theta, 1e-12);
  EXPECT_DOUBLE_EQ(j["linear_velocity"]["x"], 0.4);
  EXPECT_TRUE(rtest::same(odometry_from_json(j), o));
  // Written by another tool (no tether metadata): theta from the quaternion.
  json other = j;
  other.erase("metadata");
  EXPECT_NEAR(odometry_from_json(other).theta, o.theta, 1e-12);
}

TEST(MessageCodec, MissingOrWrongFieldsAreErrorsNamingTheField) {
  json j = to_json(tether::Target{}, 0);
  j.erase("confidence");
  try {
    target_from_json(j);
    FAIL();
  } catch (const CodecError& e) {
    EXPECT_NE(std::string(e.what()).find("'confidence'"), std::string::npos);
  }
  json w = to_json(tether::Window{}, 0);
  w["full_frame"] = "yes";
  EXPECT_THROW(window_from_json(w), CodecError);
  EXPECT_THROW(decode_packet("Target", "{not json", 0), CodecError);
  EXPECT_THROW(decode_packet("Blob", "{}", 0), CodecError);
  EXPECT_THROW(time_to_json(-1), CodecError);
}

namespace {
cv::Mat crossing_frame() {
  cv::Mat m = cv::imread(std::string(TETHER_SHARED_DATA) + "/otb/Crossing/img/0001.jpg");
  EXPECT_FALSE(m.empty());
  return m;
}
}  // namespace

TEST(ImageCodec, PngAndRawAreLosslessForEveryPixelLayout) {
  const cv::Mat bgr = crossing_frame();
  cv::Mat gray, rgb, bgra, u16, f32;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  gray.convertTo(u16, CV_16U, 257);
  gray.convertTo(f32, CV_32F, 1.0 / 255);
  const std::pair<cv::Mat, std::string> cases[] = {
      {bgr, "bgr8"}, {gray, "mono8"}, {rgb, "rgb8"}, {bgra, "bgra8"}, {u16, "16UC1"}};
  for (const auto& [pixels, enc] : cases)
    for (ImageFormat f : {ImageFormat::Png, ImageFormat::Raw}) {
      tether::Image img;
      img.pixels = pixels;
      img.encoding = enc;
      const json j = image_to_json(img, 42, {f, 90, 1});
      EXPECT_EQ(j.contains("format"), f == ImageFormat::Png) << enc;
      EXPECT_TRUE(rtest::same(image_from_json(j), img)) << enc << " as " << to_string(f);
    }
  tether::Image fimg;
  fimg.pixels = f32;
  fimg.encoding = "32FC1";
  EXPECT_TRUE(rtest::same(image_from_json(image_to_json(fimg, 1, {ImageFormat::Raw})), fimg));
  EXPECT_THROW(image_to_json(fimg, 1, {ImageFormat::Png}), CodecError);
  // A region of interest (non-continuous rows) is stored as its own pixels.
  tether::Image roi;
  roi.pixels = bgr(cv::Rect(10, 20, 101, 50));
  EXPECT_TRUE(rtest::same(image_from_json(image_to_json(roi, 1, {ImageFormat::Raw})).pixels, roi.pixels));
}

TEST(ImageCodec, JpegIsCloseAndReadableAsARealJpeg) {
  tether::Image img;
  img.pixels = crossing_frame();
  const json j = image_to_json(img, 7, {ImageFormat::Jpeg, 90, 1});
  EXPECT_EQ(j["format"], "jpeg");
  const std::string bytes = base64_decode(j["data"]);
  ASSERT_GT(bytes.size(), 2u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0xFF);  // JPEG SOI marker
  EXPECT_EQ(static_cast<unsigned char>(bytes[1]), 0xD8);
  const tether::Image back = image_from_json(j);
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  EXPECT_GT(cv::PSNR(back.pixels, img.pixels), 30.0);
}

TEST(ImageCodec, CorruptImageDataIsAClearError) {
  tether::Image img;
  img.pixels = crossing_frame();
  json j = image_to_json(img, 7, {ImageFormat::Png, 90, 1});
  j["data"] = base64_encode("not a png", 9);
  EXPECT_THROW(image_from_json(j), CodecError);
  json r = image_to_json(img, 7, {ImageFormat::Raw});
  r["height"] = 10000;
  EXPECT_THROW(image_from_json(r), CodecError);
  tether::Image empty;
  EXPECT_THROW(image_to_json(empty, 7, {}), CodecError);
}

TEST(ImageCodec, RawImageStepTimesHeightWrappingRoundIsAnErrorNotACrash) {
  // Seen while fuzzing the MCAP reader (tests/fuzz/regressions/mcap_reader/): step 2^63 and
  // height 2 made step * height 0, which passed the size check; row 1 was read 2^63 bytes on.
  const json r = {{"timestamp", {{"sec", 1}, {"nsec", 0}}}, {"frame_id", ""}, {"width", 1},
                  {"height", 2}, {"encoding", "mono8"}, {"step", uint64_t{1} << 63},
                  {"data", ""}};
  try {
    image_from_json(r);
    FAIL() << "accepted";
  } catch (const CodecError& e) {
    EXPECT_NE(std::string(e.what()).find("needs 2 rows of 9223372036854775808 bytes, has 0"),
              std::string::npos)
        << e.what();
  }
}

TEST(DepthCodec, DepthIsRawImage32FC1BitExactWithNaN) {
  const auto script = rtest::make_script(1);
  for (const auto& s : script)
    if (s.packet.is<tether::DepthImage>()) {
      const auto& d = *s.packet.as<tether::DepthImage>();
      const json j = depth_to_json(d, 3);
      EXPECT_EQ(j["encoding"], "32FC1");
      EXPECT_TRUE(rtest::same(depth_from_json(j), d));
      return;
    }
  FAIL() << "script has no depth image";
}

// SonarScan (p2os_base's sonar ring): one object per transducer, NaN ranges as "NaN", read back
// exactly; the JSON holds what tether.SonarScan declares.
TEST(Schemas, SonarScanRoundTripsAndMatchesItsSchema) {
  tether::SonarScan s;
  s.ranges = {1.255, std::nan(""), 5.0};
  s.x = {0.245, 0.227, -0.241};
  s.y = {0.027, -0.079, 0.027};
  s.heading = {0.17453292519943295, -0.5235987755982988, 2.9670597283903604};
  s.updated = {true, false, true};
  const json j = to_json(s, 9);
  const json schema = json::parse(schema_text("tether.SonarScan"));
  std::set<std::string> required, written;
  for (const auto& k : schema["required"]) required.insert(k.get<std::string>());
  for (const auto& [k, v] : j.items()) written.insert(k);
  EXPECT_EQ(written, required);
  EXPECT_EQ(j["sonars"][1]["range"], "NaN");
  EXPECT_EQ(j["sonars"][2]["updated"], true);
  const tether::Packet p = decode_packet("SonarScan", encode_packet(
      tether::Packet::of<tether::SonarScan>(std::make_shared<const tether::SonarScan>(s), 9), {}), 9);
  ASSERT_TRUE(p.is<tether::SonarScan>());
  const auto& b = *p.as<tether::SonarScan>();
  EXPECT_EQ(b.ranges[0], 1.255);
  EXPECT_TRUE(std::isnan(b.ranges[1]));
  EXPECT_EQ(b.heading, s.heading);
  EXPECT_EQ(b.updated, s.updated);
  EXPECT_EQ(b.frame_id, "base_link");
  EXPECT_EQ(channel_encoding("SonarScan", {}).schema_name, "tether.SonarScan");
  s.x.pop_back();  // a pose short: refused, not written wrong
  EXPECT_THROW(to_json(s, 9), CodecError);
}

// CameraInfo (a sensor_msgs/msg/CameraInfo stream) has a JSON form, so `tether ros2 echo` and
// a JSON log of a camera_info topic work: exact both ways, what the schema requires, and bad
// fields named.
TEST(Schemas, CameraInfoRoundTripsAndMatchesItsSchema) {
  tether::register_framework_messages();
  tether::CameraInfo c;
  c.width = 640;
  c.height = 480;
  c.fx = 525.5;
  c.fy = 0.1 + 0.2;  // not a short decimal: exact in shortest form
  c.cx = 319.75;
  c.cy = std::nan("");
  c.distortion = {0.1, -0.25, 0.001, 0.002, 0.05};
  c.frame_id = "camera_optical";
  const json j = to_json(c, 1234567890123);
  const json schema = json::parse(schema_text("tether.CameraInfo"));
  EXPECT_EQ(schema["title"], "tether.CameraInfo");
  std::set<std::string> required, written;
  for (const auto& k : schema["required"]) required.insert(k.get<std::string>());
  for (const auto& [k, v] : j.items()) written.insert(k);
  EXPECT_EQ(written, required);
  EXPECT_EQ(j["cy"], "NaN");
  const auto p = tether::Packet::of(std::make_shared<const tether::CameraInfo>(c), 1234567890123);
  EXPECT_TRUE(is_recordable("CameraInfo"));
  EXPECT_EQ(channel_encoding("CameraInfo", {}).schema_name, "tether.CameraInfo");
  const std::string text = encode_packet(p);
  EXPECT_EQ(text, j.dump());
  const tether::MessageType* mt = tether::MessageRegistry::global().find("CameraInfo");
  ASSERT_TRUE(mt && mt->json);
  const tether::Packet back = mt->json->decode(text, 1234567890123);
  const auto b = back.as<tether::CameraInfo>();
  ASSERT_TRUE(b);
  EXPECT_EQ(b->width, 640);
  EXPECT_EQ(b->height, 480);
  EXPECT_EQ(b->fx, c.fx);
  EXPECT_EQ(b->fy, c.fy);
  EXPECT_EQ(b->cx, c.cx);
  EXPECT_TRUE(std::isnan(b->cy));
  EXPECT_EQ(b->distortion, c.distortion);
  EXPECT_EQ(b->frame_id, "camera_optical");
  json bad = j;
  bad.erase("fx");
  try {
    mt->json->decode(bad.dump(), 0);
    ADD_FAILURE() << "a CameraInfo without fx decoded";
  } catch (const tether::CodecError& e) {
    EXPECT_NE(std::string(e.what()).find("'fx'"), std::string::npos) << e.what();
  }
  bad = j;
  bad["distortion"] = "none";
  EXPECT_THROW(mt->json->decode(bad.dump(), 0), tether::CodecError);
  bad = j;
  bad["width"] = -1;
  EXPECT_THROW(mt->json->decode(bad.dump(), 0), tether::CodecError);
}

// The framework's types are in the message registry with their JSON forms; what the recorder
// writes is what the codecs give, byte for byte.
TEST(Registry, EveryFrameworkTypeHasAJsonForm) {
  tether::register_framework_messages();
  tether::register_framework_messages();  // idempotent
  const auto types = tether::MessageRegistry::global().json_types();
  for (const char* t : {"Image", "DepthImage", "Target", "GroundTruth", "Window", "StateEstimate",
                        "VelocityCommand", "PanTiltCommand", "OdometryPose", "FollowerState",
                        "Path2D", "SonarScan"}) {
    EXPECT_NE(std::find(types.begin(), types.end(), t), types.end()) << t;
    EXPECT_TRUE(is_recordable(t)) << t;
    EXPECT_TRUE(is_decodable(t)) << t;
  }
  EXPECT_EQ(recordable_types(), types);
  EXPECT_FALSE(is_recordable("Empty"));
  EXPECT_FALSE(is_recordable("StereoPair"));
  tether::Image img;
  img.pixels = crossing_frame();
  img.encoding = "bgr8";
  const auto p = tether::Packet::of(std::make_shared<const tether::Image>(img), 42);
  EXPECT_EQ(encode_packet(p, {{"image_format", "png"}}),
            image_to_json(img, 42, {ImageFormat::Png, 90, 1}).dump());
  EXPECT_EQ(encode_packet(p, {{"image_format", "jpeg"}, {"jpeg_quality", "70"}}),
            image_to_json(img, 42, {ImageFormat::Jpeg, 70, 1}).dump());
  try {
    encode_packet(tether::Packet::of(std::make_shared<const tether::Empty>(), 0));
    ADD_FAILURE() << "an Empty was encoded";
  } catch (const CodecError& e) {
    EXPECT_NE(std::string(e.what()).find("'Empty' cannot be recorded"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("Target"), std::string::npos) << e.what();
  }
}

TEST(Registry, ChannelTypesComeFromMetadataElseTheSchema) {
  auto type_of = [](const std::string& schema, std::map<std::string, std::string> meta = {}) {
    McapChannel c;
    c.metadata = std::move(meta);
    McapSchema s;
    s.name = schema;
    return channel_tether_type(c, &s);
  };
  EXPECT_EQ(type_of("foxglove.CompressedImage"), "Image");
  EXPECT_EQ(type_of("foxglove.RawImage"), "Image");  // not DepthImage, which writes it too
  EXPECT_EQ(type_of("foxglove.Odometry"), "OdometryPose");
  EXPECT_EQ(type_of("tether.Target"), "Target");
  EXPECT_EQ(type_of("tether.SonarScan"), "SonarScan");
  EXPECT_EQ(type_of("tether.Empty"), "");
  EXPECT_EQ(type_of("acme.Unknown"), "");
  EXPECT_EQ(type_of("foxglove.RawImage", {{"tether_type", "DepthImage"}}), "DepthImage");
  McapChannel none;
  EXPECT_EQ(channel_tether_type(none, nullptr), "");
}

TEST(Registry, ImageOptionsAreCodecOptionsByName) {
  EXPECT_EQ(channel_encoding("Image", {}).schema_name, "foxglove.CompressedImage");
  EXPECT_EQ(channel_encoding("Image", {{"image_format", "png"}}).schema_name,
            "foxglove.CompressedImage");
  EXPECT_EQ(channel_encoding("Image", {{"image_format", "raw"}}).schema_name, "foxglove.RawImage");
  EXPECT_EQ(channel_encoding("DepthImage", {{"image_format", "jpeg"}}).schema_name,
            "foxglove.RawImage");
  const ImageEncodeOptions o = image_options({{"image_format", "raw"}, {"png_level", "9"}});
  EXPECT_EQ(o.format, ImageFormat::Raw);
  EXPECT_EQ(o.png_level, 9);
  EXPECT_EQ(o.jpeg_quality, 90);
  const ImageEncodeOptions back = image_options(codec_options({ImageFormat::Png, 55, 3}));
  EXPECT_EQ(back.format, ImageFormat::Png);
  EXPECT_EQ(back.jpeg_quality, 55);
  EXPECT_EQ(back.png_level, 3);
  for (const CodecOptions& bad : {CodecOptions{{"image_format", "gif"}},
                                  CodecOptions{{"jpeg_quality", "0"}},
                                  CodecOptions{{"jpeg_quality", "high"}},
                                  CodecOptions{{"jpeg_quality", "90%"}},
                                  CodecOptions{{"png_level", "10"}}}) {
    try {
      image_options(bad);
      ADD_FAILURE() << bad.begin()->first << " = " << bad.begin()->second << " was taken";
    } catch (const CodecError& e) {
      EXPECT_NE(std::string(e.what()).find(bad.begin()->first), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(channel_encoding("Image", {{"image_format", "gif"}}), CodecError);
}

// A field of the wrong kind deep in a message (the JSON library's own error) is a CodecError
// too, so a reader catches one type for every bad message.
TEST(Registry, JsonLibraryErrorsAreCodecErrors) {
  tether::Image img;
  img.pixels = crossing_frame();
  json j = image_to_json(img, 7, {ImageFormat::Png, 90, 1});
  j["tether_encoding"] = 5;
  EXPECT_THROW(decode_packet("Image", j.dump(), 0), CodecError);
  EXPECT_THROW(decode_packet("Target", "[1, 2]", 0), CodecError);
  EXPECT_THROW(decode_packet("Target", "", 0), CodecError);
}
