// tether's CDR against an implementation no one here wrote: @foxglove/rosmsg2-serialization
// with the official ROS 2 definitions (@foxglove/rosmsg-msgs-common). The vectors it made are
// checked in (cdr_vectors.json): every case is encoded by tether and compared byte for byte,
// and the npm bytes are decoded by tether and compared field by field, with or without node.
// Where node and the npm registry are reachable the vectors are also made afresh by
// make_cdr_vectors.js (npm installs package-lock.json into <build>/ros2-npm) and must equal
// the checked-in ones; every definition tether registers must parse with @foxglove/rosmsg
// (the official ones with exactly the official fields); and @foxglove's MessageReader must
// read every sample tether writes. TETHER_UPDATE_VECTORS=1 rewrites cdr_vectors.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "ros2_cases.hpp"
#include "scratch.hpp"
#include "shell.hpp"

using nlohmann::json;
namespace fs = std::filesystem;
using namespace ros2_test;

namespace {

const std::string kVectors = std::string(TETHER_SOURCE_DIR) + "/tests/ros2/cdr_vectors.json";
const std::string kScriptDir = std::string(TETHER_SOURCE_DIR) + "/tests/ros2";
const std::string kNpmDir = std::string(TETHER_BINARY_DIR) + "/ros2-npm";

std::string to_hex(std::string_view s) {
  static const char* d = "0123456789abcdef";
  std::string out;
  for (unsigned char c : s) {
    out.push_back(d[c >> 4]);
    out.push_back(d[c & 15]);
  }
  return out;
}

std::string from_hex(const std::string& h) {
  std::string out;
  for (size_t i = 0; i + 1 < h.size(); i += 2)
    out.push_back(static_cast<char>(std::stoi(h.substr(i, 2), nullptr, 16)));
  return out;
}

json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return json();
  return json::parse(f, nullptr, false);
}

const Case* find_case(const std::vector<Case>& all, const std::string& name) {
  for (const Case& c : all)
    if (c.name == name) return &c;
  return nullptr;
}

// Encodes (where the case is written by tether) and decodes each vector.
void check_vectors(const json& vectors) {
  ASSERT_TRUE(vectors.is_array()) << "no vectors";
  const auto all = cases();
  std::set<std::string> seen;
  for (const json& v : vectors) {
    const std::string name = v.at("name"), ros_type = v.at("ros_type");
    SCOPED_TRACE(name + " (" + ros_type + ")");
    const Case* c = find_case(all, name);
    ASSERT_NE(c, nullptr) << "vector without a case in ros2_cases.hpp";
    seen.insert(name);
    const tether::Ros2Codec* codec = form(c->tether_type, ros_type);
    ASSERT_NE(codec, nullptr);
    const std::string npm = from_hex(v.at("hex"));
    if (c->encodes) {
      ASSERT_TRUE(codec->encode) << "form is not written";
      const std::string ours = codec->encode(c->make(), Ros2Header{kStamp, c->frame}, c->options);
      EXPECT_EQ(to_hex(ours), to_hex(npm)) << "tether's bytes differ from npm's";
    }
    ASSERT_TRUE(codec->decode) << "form is not read";
    Ros2Header h;
    Packet p;
    try {
      p = codec->decode(npm, &h);
    } catch (const std::exception& e) {
      FAIL() << "tether could not read npm's bytes: " << e.what();
    }
    c->check(p, h);
  }
  for (const Case& c : all) EXPECT_TRUE(seen.count(c.name)) << "no vector for case " << c.name;
}

// Empty when the npm packages are installed, else why not.
std::string ensure_npm() {
  const std::string ready = kNpmDir + "/node_modules/@foxglove/rosmsg2-serialization/package.json";
  if (fs::exists(ready)) return "";
  if (tether_test::sh("node --version").status != 0) return "node is not installed";
  fs::create_directories(kNpmDir);
  fs::copy_file(kScriptDir + "/package.json", kNpmDir + "/package.json",
                fs::copy_options::overwrite_existing);
  fs::copy_file(kScriptDir + "/package-lock.json", kNpmDir + "/package-lock.json",
                fs::copy_options::overwrite_existing);
  // flock: test cases run in parallel and must not install twice at once.
  const auto s = tether_test::sh("cd '" + kNpmDir + "' && flock install.lock sh -c '[ -e " + ready +
                                 " ] || timeout 300 npm ci --no-audit --no-fund --loglevel=error'");
  if (s.status != 0 || !fs::exists(ready))
    return "npm could not install the packages of tests/ros2/package-lock.json (registry "
           "unreachable?): " + s.out;
  return "";
}

// Every ROS 2 form's definition, and (when `samples`) tether's sample of each encoding case.
json run_npm(bool samples) {
  tether::register_framework_messages();
  const auto& reg = tether::MessageRegistry::global();
  json defs = json::object();
  for (const std::string& name : reg.ros2_types())
    for (const tether::Ros2Codec& c : reg.find(name)->ros2) defs[c.ros_type] = c.definition;
  json smp = json::object();
  if (samples)
    for (const Case& c : cases()) {
      if (!c.encodes) continue;
      const json vec = read_json(kVectors);
      for (const json& v : vec.at("vectors"))
        if (v.at("name") == c.name) {
          const tether::Ros2Codec* codec = form(c.tether_type, v.at("ros_type"));
          if (!codec) continue;
          smp[c.name] = {{"ros_type", codec->ros_type},
                         {"hex", to_hex(codec->encode(c.make(), Ros2Header{kStamp, c.frame},
                                                      c.options))}};
        }
    }
  const std::string d = tether_test::scratch_path("ros2_defs.json"),
                    s = tether_test::scratch_path("ros2_samples.json"),
                    o = tether_test::scratch_path("ros2_vectors_out.json");
  std::ofstream(d) << defs.dump();
  std::ofstream(s) << smp.dump();
  const auto r = tether_test::sh("NODE_PATH='" + kNpmDir + "/node_modules' node '" + kScriptDir +
                                 "/make_cdr_vectors.js' '" + d + "' '" + o + "' '" + s + "'");
  EXPECT_EQ(r.status, 0) << r.out;
  json out = read_json(o);
  if (!out.is_object()) ADD_FAILURE() << "make_cdr_vectors.js wrote no report:\n" << r.out;
  return out;
}

}  // namespace

TEST(Ros2Vectors, CheckedInVectorsMatchTetherBothWays) {
  const json v = read_json(kVectors);
  ASSERT_TRUE(v.is_object()) << kVectors << " is missing or not JSON";
  check_vectors(v.at("vectors"));
}

TEST(Ros2Vectors, NpmMakesTheCheckedInVectorsAndParsesEveryDefinition) {
  const std::string why = ensure_npm();
  if (!why.empty()) GTEST_SKIP() << why;
  json out = run_npm(false);
  ASSERT_TRUE(out.is_object());
  EXPECT_EQ(out.at("errors"), json::array()) << out.at("errors").dump(1);
  // Every registered form's definition parsed.
  tether::register_framework_messages();
  size_t forms = 0;
  const auto& reg = tether::MessageRegistry::global();
  for (const std::string& name : reg.ros2_types())
    for (const tether::Ros2Codec& c : reg.find(name)->ros2) {
      ++forms;
      EXPECT_EQ(out["definitions"][c.ros_type].value("ok", false), true)
          << c.ros_type << ": " << out["definitions"][c.ros_type].dump();
    }
  EXPECT_GE(forms, 16u);
  const json fresh = json{{"generator", out.at("generator")}, {"vectors", out.at("vectors")}};
  if (std::getenv("TETHER_UPDATE_VECTORS")) {
    std::ofstream(kVectors) << fresh.dump(1) << "\n";
    GTEST_SKIP() << "rewrote " << kVectors;
  }
  const json checked_in = read_json(kVectors);
  ASSERT_TRUE(checked_in.is_object());
  EXPECT_EQ(fresh.at("vectors"), checked_in.at("vectors"))
      << "make_cdr_vectors.js now makes other vectors than cdr_vectors.json holds: run this "
         "test with TETHER_UPDATE_VECTORS=1 and review the difference";
  check_vectors(fresh.at("vectors"));
}

TEST(Ros2Vectors, NpmReaderReadsEverySampleTetherWrites) {
  const std::string why = ensure_npm();
  if (!why.empty()) GTEST_SKIP() << why;
  json out = run_npm(true);
  ASSERT_TRUE(out.is_object());
  EXPECT_EQ(out.at("errors"), json::array()) << out.at("errors").dump(1);
  // What MessageReader read is the message the vector was made from.
  const json checked_in = read_json(kVectors);
  size_t n = 0;
  for (const json& v : checked_in.at("vectors")) {
    if (!out["decoded"].contains(v.at("name"))) continue;
    ++n;
    EXPECT_EQ(out["decoded"][v.at("name").get<std::string>()], v.at("message")) << v.at("name");
  }
  EXPECT_GE(n, 15u);
}
