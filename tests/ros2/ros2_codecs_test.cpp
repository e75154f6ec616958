// The framework's ROS 2 forms beyond the npm vectors (ros2_vectors_test.cpp): the rosbag2 text
// of each definition, compressed images, camera info, options, stamps and frames, and bad
// samples (truncated, wrong encapsulation, lengths past the end, unknown encodings), each a
// CodecError that says what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <cctype>
#include <sstream>

#include <tether/cdr.hpp>
#include "ros2_cases.hpp"
#include "error_of.hpp"

using namespace ros2_test;
using tether::CodecError;

namespace {

const std::string kSource = TETHER_SOURCE_DIR;


#define EXPECT_ERROR(expr, text)                                        \
  do {                                                                  \
    const std::string e_ = error_of([&] { (void)(expr); });             \
    EXPECT_NE(e_.find(text), std::string::npos) << "error was: " << e_; \
  } while (0)

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string from_hex(const std::string& h) {
  std::string out;
  for (size_t i = 0; i + 1 < h.size(); i += 2)
    out.push_back(static_cast<char>(std::stoi(h.substr(i, 2), nullptr, 16)));
  return out;
}

// The dependencies named by a definition's "MSG: " lines, in order.
std::vector<std::string> msg_lines(const std::string& def) {
  std::vector<std::string> out;
  const std::string sep = "\n" + std::string(80, '=') + "\nMSG: ";
  for (size_t at = def.find(sep); at != std::string::npos; at = def.find(sep, at + 1)) {
    const size_t start = at + sep.size();
    out.push_back(def.substr(start, def.find('\n', start) - start));
  }
  return out;
}

// A raw sensor_msgs/msg/Image sample written field by field.
std::string raw_image(uint32_t h, uint32_t w, const std::string& enc, uint32_t step,
                      const std::string& data, uint8_t big_endian = 0) {
  tether::cdr::Writer wr;
  wr.i32(1);
  wr.u32(2);
  wr.string("cam");
  wr.u32(h);
  wr.u32(w);
  wr.string(enc);
  wr.u8(big_endian);
  wr.u32(step);
  wr.bytes(data.data(), data.size());
  return wr.take();
}

std::string compressed(const std::string& format, const std::string& data) {
  tether::cdr::Writer wr;
  wr.i32(1);
  wr.u32(2);
  wr.string("cam");
  wr.string(format);
  wr.bytes(data.data(), data.size());
  return wr.take();
}

tether::Image colour_image() {
  tether::Image img;
  img.pixels = cv::Mat(48, 64, CV_8UC3);
  for (int y = 0; y < img.pixels.rows; ++y)
    for (int x = 0; x < img.pixels.cols; ++x)
      img.pixels.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 4, y * 5, 128);
  return img;
}

}  // namespace

TEST(Ros2Definitions, AreRosbag2sFullTextsInItsOrder) {
  const auto* odom = form("OdometryPose", "nav_msgs/msg/Odometry");
  ASSERT_NE(odom, nullptr);
  // rosbag2 (LocalMessageDefinitionSource): depth first, each type's dependencies sorted.
  EXPECT_EQ(msg_lines(odom->definition),
            (std::vector<std::string>{"geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose",
                                      "geometry_msgs/Point", "geometry_msgs/Quaternion",
                                      "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist",
                                      "geometry_msgs/Vector3", "std_msgs/Header",
                                      "builtin_interfaces/Time"}));
  EXPECT_EQ(odom->definition.rfind("# This represents an estimate of a position and velocity", 0),
            0u);
  const auto* det = form("Target", "vision_msgs/msg/Detection2D");
  ASSERT_NE(det, nullptr);
  EXPECT_EQ(msg_lines(det->definition),
            (std::vector<std::string>{"std_msgs/Header", "builtin_interfaces/Time",
                                      "vision_msgs/BoundingBox2D", "vision_msgs/Pose2D",
                                      "vision_msgs/Point2D", "vision_msgs/ObjectHypothesisWithPose",
                                      "geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose",
                                      "geometry_msgs/Point", "geometry_msgs/Quaternion",
                                      "vision_msgs/ObjectHypothesis"}));
  // No type twice (nav_msgs/Path's PoseStamped has a Header of its own).
  const auto* path = form("Path2D", "nav_msgs/msg/Path");
  ASSERT_NE(path, nullptr);
  EXPECT_EQ(msg_lines(path->definition),
            (std::vector<std::string>{"geometry_msgs/PoseStamped", "geometry_msgs/Pose",
                                      "geometry_msgs/Point", "geometry_msgs/Quaternion",
                                      "std_msgs/Header", "builtin_interfaces/Time"}));
  // Between a text and the next delimiter: the text's own final newline and one more.
  const std::string twist = form("VelocityCommand", "geometry_msgs/msg/Twist")->definition;
  EXPECT_NE(twist.find("Vector3  angular\n\n" + std::string(80, '=') + "\nMSG: geometry_msgs/Vector3\n"),
            std::string::npos)
      << twist;
}

TEST(Ros2Definitions, TetherMsgsAreTheFilesOfTheRos2Package) {
  for (const char* name : {"FollowerState", "StateEstimate", "Window", "GroundTruth", "SonarScan"}) {
    SCOPED_TRACE(name);
    const auto* c = form(name, std::string("tether_msgs/msg/") + name);
    ASSERT_NE(c, nullptr);
    const std::string file = read_file(kSource + "/ros2/tether_msgs/msg/" + name + ".msg");
    ASSERT_FALSE(file.empty());
    EXPECT_EQ(c->definition.substr(0, file.size()), file);
    EXPECT_EQ(msg_lines(c->definition),
              (std::vector<std::string>{"std_msgs/Header", "builtin_interfaces/Time"}));
    // The package builds each of them.
    EXPECT_NE(read_file(kSource + "/ros2/tether_msgs/CMakeLists.txt")
                  .find(std::string("\"msg/") + name + ".msg\""),
              std::string::npos);
  }
}

TEST(Ros2Definitions, TheRos2PackageBuildsEveryMsgFileItShips) {
  namespace fs = std::filesystem;
  const std::string pkg = kSource + "/ros2/tether_msgs";
  const std::string xml = read_file(pkg + "/package.xml");
  for (const char* needle : {"<package format=\"3\">", "<name>tether_msgs</name>",
                             "<buildtool_depend>rosidl_default_generators</buildtool_depend>",
                             "<depend>std_msgs</depend>",
                             "<exec_depend>rosidl_default_runtime</exec_depend>",
                             "<member_of_group>rosidl_interface_packages</member_of_group>",
                             "<build_type>ament_cmake</build_type>"})
    EXPECT_NE(xml.find(needle), std::string::npos) << needle;
  const std::string cmake = read_file(pkg + "/CMakeLists.txt");
  EXPECT_NE(cmake.find("rosidl_generate_interfaces(${PROJECT_NAME}"), std::string::npos);
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(pkg + "/msg")) {
    const std::string name = e.path().stem().string();
    SCOPED_TRACE(name);
    ++files;
    EXPECT_NE(cmake.find("\"msg/" + name + ".msg\""), std::string::npos);
    // Each has a tether type of the same name that reads and writes it.
    const auto* c = form(name, "tether_msgs/msg/" + name);
    ASSERT_NE(c, nullptr);
    // rosidl's rules: field names lower case, constants upper case.
    std::istringstream lines(read_file(e.path().string()));
    for (std::string line; std::getline(lines, line);) {
      line = line.substr(0, line.find('#'));
      std::istringstream words(line);
      std::string type, field;
      if (!(words >> type >> field)) continue;
      const std::string id = field.substr(0, field.find('='));
      const bool constant = field.find('=') != std::string::npos;
      for (char ch : id)
        EXPECT_TRUE(constant ? (std::isupper(static_cast<unsigned char>(ch)) || ch == '_' ||
                                std::isdigit(static_cast<unsigned char>(ch)))
                             : (std::islower(static_cast<unsigned char>(ch)) || ch == '_' ||
                                std::isdigit(static_cast<unsigned char>(ch))))
            << line;
    }
  }
  EXPECT_EQ(files, 5u);
}

TEST(Ros2Forms, EveryMappedTypeHasItsForms) {
  tether::register_framework_messages();
  const auto& reg = tether::MessageRegistry::global();
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"Image", "sensor_msgs/msg/Image"},          {"Image", "sensor_msgs/msg/CompressedImage"},
      {"Image", "sensor_msgs/msg/CameraInfo"},     {"DepthImage", "sensor_msgs/msg/Image"},
      {"DepthImage", "sensor_msgs/msg/CameraInfo"}, {"CameraInfo", "sensor_msgs/msg/CameraInfo"},
      {"Target", "vision_msgs/msg/Detection2D"},   {"VelocityCommand", "geometry_msgs/msg/Twist"},
      {"VelocityCommand", "geometry_msgs/msg/TwistStamped"},
      {"OdometryPose", "nav_msgs/msg/Odometry"},   {"Path2D", "nav_msgs/msg/Path"},
      {"PanTiltCommand", "sensor_msgs/msg/JointState"},
      {"FollowerState", "tether_msgs/msg/FollowerState"},
      {"StateEstimate", "tether_msgs/msg/StateEstimate"}, {"Window", "tether_msgs/msg/Window"},
      {"GroundTruth", "tether_msgs/msg/GroundTruth"}, {"SonarScan", "tether_msgs/msg/SonarScan"}};
  for (const auto& [type, ros] : expected) {
    SCOPED_TRACE(type + " " + ros);
    const tether::MessageType* t = reg.find(type);
    ASSERT_NE(t, nullptr);
    const tether::Ros2Codec* c = t->ros2_form(ros);
    ASSERT_NE(c, nullptr);
    EXPECT_TRUE(c->encode);
    // Camera info from an Image or a DepthImage is only written.
    EXPECT_EQ(static_cast<bool>(c->decode),
              !(ros == "sensor_msgs/msg/CameraInfo" && type != "CameraInfo"));
  }
  // What a publisher sends when no ROS type is named.
  EXPECT_EQ(reg.find("Image")->default_ros2_out()->ros_type, "sensor_msgs/msg/Image");
  EXPECT_EQ(reg.find("VelocityCommand")->default_ros2_out()->ros_type, "geometry_msgs/msg/Twist");
}

TEST(Ros2Images, CompressedPngIsLosslessAndJpegClose) {
  const tether::Image img = colour_image();
  const auto* c = form("Image", "sensor_msgs/msg/CompressedImage");
  ASSERT_NE(c, nullptr);
  const std::string png = c->encode(packet(img), {kStamp, "cam"}, {{"image_format", "png"}});
  tether::Ros2Header h;
  auto back = c->decode(png, &h).as<tether::Image>();
  EXPECT_EQ(h.stamp_ns, kStamp);
  EXPECT_EQ(back->encoding, "bgr8");
  EXPECT_EQ(cv::norm(back->pixels, img.pixels, cv::NORM_INF), 0);
  // The format string as compressed_image_transport writes it.
  tether::cdr::Reader r(png, "t");
  r.i32("s");
  r.u32("n");
  r.string("f");
  EXPECT_EQ(r.string("format"), "bgr8; png compressed bgr8");

  const std::string jpeg = c->encode(packet(img), {kStamp, "cam"}, {});
  tether::cdr::Reader rj(jpeg, "t");
  rj.i32("s");
  rj.u32("n");
  rj.string("f");
  EXPECT_EQ(rj.string("format"), "bgr8; jpeg compressed bgr8");
  EXPECT_EQ(rj.bytes("data").substr(0, 2), "\xff\xd8");
  auto j = c->decode(jpeg, nullptr).as<tether::Image>();
  EXPECT_LT(cv::norm(j->pixels, img.pixels, cv::NORM_L1) / img.pixels.total() / 3, 3.0);

  tether::Image mono;
  mono.encoding = "mono8";
  cv::cvtColor(img.pixels, mono.pixels, cv::COLOR_BGR2GRAY);
  const std::string m = c->encode(packet(mono), {kStamp, ""}, {{"image_format", "png"}});
  tether::cdr::Reader rm(m, "t");
  rm.i32("s");
  rm.u32("n");
  rm.string("f");
  EXPECT_EQ(rm.string("format"), "mono8; png compressed ");
  auto mb = c->decode(m, nullptr).as<tether::Image>();
  EXPECT_EQ(mb->encoding, "mono8");
  EXPECT_EQ(cv::norm(mb->pixels, mono.pixels, cv::NORM_INF), 0);

  EXPECT_ERROR(c->encode(packet(img), {kStamp, ""}, {{"image_format", "raw"}}), "not compressed");
  // 16-bit mono goes out as a 16-bit PNG; tether reads it back as mono8 (value / 256).
  tether::Image m16;
  m16.pixels = cv::Mat(2, 2, CV_16UC1, cv::Scalar(0x1234));
  m16.encoding = "mono16";
  const std::string s16 = c->encode(packet(m16), {kStamp, ""}, {{"image_format", "png"}});
  tether::cdr::Reader r16(s16, "t");
  r16.i32("s");
  r16.u32("n");
  r16.string("f");
  EXPECT_EQ(r16.string("format"), "mono16; png compressed ");
  EXPECT_EQ(c->decode(s16, nullptr).as<tether::Image>()->pixels.at<uint8_t>(1, 1), 0x12);
  EXPECT_ERROR(c->encode(packet(m16), {kStamp, ""}, {}), "cannot be sent as jpeg");
}

TEST(Ros2Images, RgbImagesAreSentAsRgbAndReadAsBgr) {
  tether::Image rgb = colour_image();
  rgb.encoding = "rgb8";
  const auto* c = form("Image", "sensor_msgs/msg/Image");
  ASSERT_NE(c, nullptr);
  auto back = c->decode(c->encode(packet(rgb), {kStamp, ""}, {}), nullptr).as<tether::Image>();
  EXPECT_EQ(back->encoding, "bgr8");
  cv::Mat bgr;
  cv::cvtColor(rgb.pixels, bgr, cv::COLOR_RGB2BGR);
  EXPECT_EQ(cv::norm(back->pixels, bgr, cv::NORM_INF), 0);
  // ... and through CompressedImage too.
  const auto* cc = form("Image", "sensor_msgs/msg/CompressedImage");
  auto p = cc->decode(cc->encode(packet(rgb), {kStamp, ""}, {{"image_format", "png"}}), nullptr);
  EXPECT_EQ(cv::norm(p.as<tether::Image>()->pixels, bgr, cv::NORM_INF), 0);
}

TEST(Ros2Images, AViewIntoALargerImageIsSentWithoutItsNeighbours) {
  const tether::Image whole = colour_image();
  tether::Image roi;
  roi.pixels = whole.pixels(cv::Rect(5, 7, 11, 13));  // not continuous
  ASSERT_FALSE(roi.pixels.isContinuous());
  const auto* c = form("Image", "sensor_msgs/msg/Image");
  ASSERT_NE(c, nullptr);
  const std::string s = c->encode(packet(roi), {kStamp, ""}, {});
  auto back = c->decode(s, nullptr).as<tether::Image>();
  EXPECT_EQ(back->pixels.size(), cv::Size(11, 13));
  EXPECT_EQ(cv::norm(back->pixels, roi.pixels, cv::NORM_INF), 0);
  tether::DepthImage d;
  cv::Mat full(20, 30, CV_32FC1);
  cv::randu(full, 0.f, 10.f);
  d.depth = full(cv::Rect(3, 4, 5, 6));
  const auto* dc = form("DepthImage", "sensor_msgs/msg/Image");
  auto db = dc->decode(dc->encode(packet(d), {kStamp, ""}, {}), nullptr).as<tether::DepthImage>();
  EXPECT_EQ(cv::norm(db->depth, d.depth, cv::NORM_INF), 0);
}

TEST(Ros2Images, CameraInfoOfAnImageAndBack) {
  tether::Image img = colour_image();
  const auto* out = form("Image", "sensor_msgs/msg/CameraInfo");
  const auto* in = form("CameraInfo", "sensor_msgs/msg/CameraInfo");
  ASSERT_NE(out, nullptr);
  ASSERT_NE(in, nullptr);
  // No intrinsics known: the image's size, zeros elsewhere.
  auto c = in->decode(out->encode(packet(img), {kStamp, "cam"}, {}), nullptr).as<tether::CameraInfo>();
  EXPECT_EQ(c->width, 64);
  EXPECT_EQ(c->height, 48);
  EXPECT_TRUE(c->distortion.empty());
  img.camera = camera_640();
  c = in->decode(out->encode(packet(img), {kStamp, "cam"}, {}), nullptr).as<tether::CameraInfo>();
  EXPECT_EQ(c->fx, 500);
  EXPECT_EQ(c->cy, 240);
  EXPECT_EQ(c->distortion, camera_640().distortion);
  EXPECT_EQ(c->frame_id, "cam");  // the publisher's frame
  // A depth image's camera too.
  tether::DepthImage d;
  d.depth = cv::Mat(4, 6, CV_32FC1, cv::Scalar(1));
  const auto* dout = form("DepthImage", "sensor_msgs/msg/CameraInfo");
  c = in->decode(dout->encode(packet(d), {kStamp, ""}, {}), nullptr).as<tether::CameraInfo>();
  EXPECT_EQ(c->width, 6);
}

TEST(Ros2Images, CameraInfoOfAnotherDistortionModelIsRefused) {
  tether::cdr::Writer w;
  w.i32(1);
  w.u32(0);
  w.string("cam");
  w.u32(480);
  w.u32(640);
  w.string("equidistant");
  w.sequence(std::vector<double>{0.1, 0.01, 0, 0});
  for (int i = 0; i < 30; ++i) w.f64(1);
  for (int i = 0; i < 6; ++i) w.u32(0);
  w.boolean(false);
  EXPECT_ERROR(form("CameraInfo", "sensor_msgs/msg/CameraInfo")->decode(w.data(), nullptr),
               "distortion_model 'equidistant'");
}

TEST(Ros2Detection, AbsentTargetIsAnEmptyListOrNothing) {
  const auto* c = form("Target", "vision_msgs/msg/Detection2D");
  ASSERT_NE(c, nullptr);
  const tether::Target absent;
  EXPECT_FALSE(c->encode(packet(absent), {kStamp, ""}, {}).empty());
  EXPECT_FALSE(c->encode(packet(absent), {kStamp, ""}, {{"absent", "empty"}}).empty());
  EXPECT_TRUE(c->encode(packet(absent), {kStamp, ""}, {{"absent", "skip"}}).empty());
  tether::Target present;
  present.present = true;
  EXPECT_FALSE(c->encode(packet(present), {kStamp, ""}, {{"absent", "skip"}}).empty());
  EXPECT_ERROR(c->encode(packet(absent), {kStamp, ""}, {{"absent", "never"}}), "'never'");
}

TEST(Ros2Stamps, OutOfRangeStampsAreRefusedAndNegativeOnesKept) {
  const auto* c = form("VelocityCommand", "geometry_msgs/msg/TwistStamped");
  ASSERT_NE(c, nullptr);
  const tether::VelocityCommand v;
  EXPECT_ERROR(c->encode(packet(v), {int64_t{3000000000} * 1000000000, ""}, {}),
               "does not fit header.stamp");
  tether::Ros2Header h;
  c->decode(c->encode(packet(v), {-1, ""}, {}), &h);
  EXPECT_EQ(h.stamp_ns, -1);
  const std::string sample = c->encode(packet(v), {-1, ""}, {});
  tether::cdr::Reader r(sample, "t");
  EXPECT_EQ(r.i32("sec"), -1);
  EXPECT_EQ(r.u32("nanosec"), 999999999u);
}

TEST(Ros2Frames, APathNamesItsOwnFrame) {
  const auto* c = form("Path2D", "nav_msgs/msg/Path");
  ASSERT_NE(c, nullptr);
  tether::Path2D p;
  p.frame_id = "odom";
  tether::Ros2Header h;
  c->decode(c->encode(packet(p), {kStamp, "map"}, {}), &h);
  EXPECT_EQ(h.frame_id, "odom");
  p.frame_id.clear();
  c->decode(c->encode(packet(p), {kStamp, "map"}, {}), &h);
  EXPECT_EQ(h.frame_id, "map");
}

TEST(Ros2BadSamples, EveryTruncationOfEveryVectorIsACodecError) {
  const auto v = nlohmann::json::parse(read_file(kSource + "/tests/ros2/cdr_vectors.json"));
  const auto all = cases();
  size_t tried = 0;
  for (const auto& vec : v.at("vectors")) {
    const std::string name = vec.at("name");
    SCOPED_TRACE(name);
    std::string type;
    for (const Case& c : all)
      if (c.name == name) type = c.tether_type;
    const auto* c = form(type, vec.at("ros_type"));
    ASSERT_NE(c, nullptr);
    const std::string full = from_hex(vec.at("hex"));
    for (size_t n = 0; n < full.size(); ++n) {
      ++tried;
      const std::string e = error_of([&] { c->decode(std::string_view(full).substr(0, n), nullptr); });
      EXPECT_FALSE(e.empty()) << "prefix of " << n << " bytes";
      if (n >= 4) {
        EXPECT_NE(e.find(c->ros_type), std::string::npos) << e;
      }
    }
  }
  EXPECT_GT(tried, 1000u);
}

TEST(Ros2BadSamples, WrongEncapsulationAndLengthsPastTheEnd) {
  const auto* c = form("Image", "sensor_msgs/msg/Image");
  ASSERT_NE(c, nullptr);
  std::string s = raw_image(1, 2, "mono8", 2, "ab");
  ASSERT_NO_THROW(c->decode(s, nullptr));
  std::string x2 = s;
  x2[1] = 0x07;
  EXPECT_ERROR(c->decode(x2, nullptr), "wrong encapsulation header 00 07");
  // The data's count (the last uint32 before the 2 bytes) claims 1 GB.
  std::string big = s;
  const size_t count_at = big.size() - 2 - 4;
  big[count_at + 3] = 0x40;
  EXPECT_ERROR(c->decode(big, nullptr), "sequence 'data' length 1073741826");
  EXPECT_ERROR(c->decode(big, nullptr), "past the end");
  // A string length past the end.
  tether::cdr::Writer w;
  w.i32(1);
  w.u32(2);
  w.u32(1000);
  EXPECT_ERROR(c->decode(w.data(), nullptr), "string 'header.frame_id' of length 1000");
}

TEST(Ros2BadSamples, ImagesThatDoNotHoldWhatTheySay) {
  const auto* c = form("Image", "sensor_msgs/msg/Image");
  const auto* d = form("DepthImage", "sensor_msgs/msg/Image");
  ASSERT_NE(c, nullptr);
  ASSERT_NE(d, nullptr);
  EXPECT_ERROR(c->decode(raw_image(1, 1, "yuv422", 2, "ab"), nullptr),
               "unknown image encoding 'yuv422'");
  EXPECT_ERROR(c->decode(raw_image(1, 1, "32FC1", 4, "abcd"), nullptr), "DepthImage");
  // REP 118 depth in mm is never grey levels: a depth topic reads only as a DepthImage.
  EXPECT_ERROR(c->decode(raw_image(1, 1, "16UC1", 2, "ab"), nullptr), "is a depth image");
  EXPECT_ERROR(d->decode(raw_image(1, 1, "mono16", 2, "ab"), nullptr), "not a depth image");
  EXPECT_ERROR(d->decode(raw_image(1, 1, "bgr8", 3, "abc"), nullptr), "not a depth image");
  EXPECT_ERROR(c->decode(raw_image(2, 2, "bgr8", 6, std::string(11, 'x')), nullptr),
               "data of 11 bytes is shorter than 2 rows of step 6");
  EXPECT_ERROR(c->decode(raw_image(1, 4, "bgr8", 6, std::string(12, 'x')), nullptr),
               "step 6 is shorter than a row");
  EXPECT_ERROR(c->decode(raw_image(0, 4, "bgr8", 12, ""), nullptr), "has no pixels");
  EXPECT_ERROR(c->decode(raw_image(100000, 100000, "mono8", 100000, "x"), nullptr),
               "larger than tether takes");
  // mono16 big-endian is swapped before scaling.
  auto m = c->decode(raw_image(1, 1, "mono16", 2, "\x12\x34", 1), nullptr).as<tether::Image>();
  EXPECT_EQ(m->pixels.at<uint8_t>(0, 0), 0x12);
}

TEST(Ros2BadSamples, CompressedImagesThatDoNotDecode) {
  const auto* c = form("Image", "sensor_msgs/msg/CompressedImage");
  ASSERT_NE(c, nullptr);
  EXPECT_ERROR(c->decode(compressed("jpeg", "hello"), nullptr), "neither a JPEG nor a PNG");
  EXPECT_ERROR(c->decode(compressed("16UC1; compressedDepth png", "x"), nullptr),
               "compressed_depth_image_transport");
  // A PNG header that claims 100000 x 100000 pixels is refused before it is decoded.
  std::vector<uchar> png;
  cv::imencode(".png", colour_image().pixels, png);
  std::string huge(png.begin(), png.end());
  for (int i : {16, 20}) {
    huge[i] = 0;
    huge[i + 1] = 0x01;
    huge[i + 2] = static_cast<char>(0x86);
    huge[i + 3] = static_cast<char>(0xa0);
  }
  EXPECT_ERROR(c->decode(compressed("png", huge), nullptr), "100000x100000 pixels");
  std::string cut(png.begin(), png.begin() + png.size() / 2);
  EXPECT_ERROR(c->decode(compressed("png", cut), nullptr), "does not decode");
}

TEST(Ros2BadSamples, FieldsOutsideWhatTetherHolds) {
  tether::cdr::Writer j;
  j.i32(1);
  j.u32(2);
  j.string("head");
  j.sequence_length(2);
  j.string("pan");
  j.string("roll");
  j.sequence(std::vector<double>{1, 2});
  j.sequence(std::vector<double>{});
  j.sequence(std::vector<double>{});
  EXPECT_ERROR(form("PanTiltCommand", "sensor_msgs/msg/JointState")->decode(j.data(), nullptr),
               "without both 'pan' and 'tilt' (pan, roll)");
  tether::cdr::Writer j2;
  j2.i32(1);
  j2.u32(2);
  j2.string("head");
  j2.sequence_length(2);
  j2.string("tilt");
  j2.string("pan");
  j2.sequence(std::vector<double>{1, 2, 3});
  j2.sequence(std::vector<double>{});
  j2.sequence(std::vector<double>{});
  EXPECT_ERROR(form("PanTiltCommand", "sensor_msgs/msg/JointState")->decode(j2.data(), nullptr),
               "2 names but 3 position values");

  tether::cdr::Writer f;
  f.i32(1);
  f.u32(2);
  f.string("");
  f.u8(9);
  EXPECT_ERROR(form("FollowerState", "tether_msgs/msg/FollowerState")->decode(f.data(), nullptr),
               "mode 9 is not one of");

  tether::cdr::Writer s;
  s.i32(1);
  s.u32(2);
  s.string("");
  s.sequence_length(0);
  s.sequence(std::vector<double>{1, 2});
  s.sequence(std::vector<double>{1, 2, 3});
  s.boolean(false);
  EXPECT_ERROR(form("StateEstimate", "tether_msgs/msg/StateEstimate")->decode(s.data(), nullptr),
               "covariance has 3 values for a state of 2");
}

TEST(Ros2Samples, BigEndianSamplesAreRead) {
  // geometry_msgs/msg/Twist, CDR_BE: linear.x = 1.0, angular.z = -2.0.
  std::string s = {0, 0, 0, 0};
  auto be = [&](double v) {
    uint64_t u;
    std::memcpy(&u, &v, 8);
    for (int i = 7; i >= 0; --i) s.push_back(static_cast<char>(u >> (8 * i)));
  };
  for (double v : {1.0, 0.0, 0.0, 0.0, 0.0, -2.0}) be(v);
  auto v = form("VelocityCommand", "geometry_msgs/msg/Twist")->decode(s, nullptr);
  EXPECT_EQ(v.as<tether::VelocityCommand>()->linear, 1.0);
  EXPECT_EQ(v.as<tether::VelocityCommand>()->angular, -2.0);
}
