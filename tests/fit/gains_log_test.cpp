// `tether fit gains` on MCAP logs as the recorder writes them: commands and responses of known
// plants at different rates and offsets, so the alignment matters; the base's channels found
// by type, the head's named with --command/--response, a constant axis skipped, truncated logs,
// and errors that name the file, topic and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include <tether/json_messages.hpp>

#include "cli_run.hpp"
#include "control_laws.hpp"
#include "mcap_writer.hpp"
#include "packet_codec.hpp"
#include "plant_model.hpp"
#include "response_log.hpp"
#include "scratch.hpp"
#include "track_data.hpp"

using namespace tether::fit;
namespace rec = tether::record;
namespace msgs = tether::msgs;
namespace fs = std::filesystem;

namespace {

// Steady-clock stamps of a machine up for 20 days: seconds in a double would lose the
// nanoseconds, so the reader must subtract in integers.
constexpr int64_t kBoot = 1'728'000'123'456'789LL;

using tether_test::CliRun;
using tether_test::run_tether;

// Messages of several channels, written in stamp order as a recorder receives them.
class LogWriter {
 public:
  explicit LogWriter(const std::string& path) : path_(path), w_(path) {}

  // A channel as mcap_recorder writes it; `tether_type` false: as another tool would (typed
  // by its schema name only).
  uint16_t typed(const std::string& topic, const std::string& type, bool tether_type = true) {
    const rec::ChannelEncoding e = rec::channel_encoding(type, {});
    const uint16_t s = w_.add_schema(e.schema_name, e.schema_encoding, e.schema_text);
    std::map<std::string, std::string> meta;
    if (tether_type) meta = {{"tether_type", type}, {"tether_input", "in0"}};
    return w_.add_channel(s, topic, e.message_encoding, meta);
  }
  // A message type tether has no codec for (a head driver's joint state).
  uint16_t custom(const std::string& topic, const std::string& schema) {
    const uint16_t s = w_.add_schema(schema, "jsonschema", R"({"type": "object"})");
    return w_.add_channel(s, topic, "json");
  }
  void add(uint16_t channel, int64_t stamp_ns, const nlohmann::json& j) {
    msgs_.push_back({stamp_ns, channel, j.dump()});
  }
  std::string close() {
    std::stable_sort(msgs_.begin(), msgs_.end(),
                     [](const Msg& a, const Msg& b) { return a.stamp < b.stamp; });
    std::map<uint16_t, uint32_t> seq;
    for (const Msg& m : msgs_) {
      const auto t = static_cast<uint64_t>(m.stamp);
      w_.write_message(m.channel, seq[m.channel]++, t, t, m.data);
    }
    w_.close();
    return path_;
  }

 private:
  struct Msg {
    int64_t stamp;
    uint16_t channel;
    std::string data;
  };
  std::string path_;
  rec::McapWriter w_;
  std::vector<Msg> msgs_;
};

// Stamps (ns from kBoot) every `period` s from `offset` s, jittered by +-jitter periods.
std::vector<int64_t> stamps(double duration, double period, double offset, double jitter,
                            std::mt19937_64& rng) {
  std::uniform_real_distribution<double> j(-jitter, jitter);
  std::vector<int64_t> t;
  for (double k = 0; offset + k * period < duration; ++k)
    t.push_back(std::llround((offset + (k + j(rng)) * period) * 1e9));
  return t;
}

// Commands at the command stamps: random levels held 0.3 to 2 s (speed: forward only).
std::vector<double> steps(const std::vector<int64_t>& at, double amplitude, bool forward,
                          std::mt19937_64& rng) {
  std::uniform_real_distribution<double> hold(0.3, 2.0), level(-1, 1);
  std::vector<double> u;
  double next = 0, value = 0;
  for (int64_t t : at) {
    if (t * 1e-9 >= next) {
      value = amplitude * (forward ? 0.5 * (level(rng) + 1) : level(rng));
      next = t * 1e-9 + hold(rng);
    }
    u.push_back(value);
  }
  return u;
}

// The plant's exact response at the response stamps to the commands it received at theirs
// (at rest with u = 0 before the first), plus Gaussian noise.
std::vector<double> respond(const Plant& p, const std::vector<int64_t>& cmd_at,
                            const std::vector<double>& u, const std::vector<int64_t>& resp_at,
                            double noise, std::mt19937_64& rng) {
  std::vector<int64_t> grid{0};
  grid.insert(grid.end(), cmd_at.begin(), cmd_at.end());
  grid.insert(grid.end(), resp_at.begin(), resp_at.end());
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  std::vector<double> t, held;
  size_t next = 0;
  double value = 0;
  for (int64_t g : grid) {
    while (next < cmd_at.size() && cmd_at[next] <= g) value = u[next++];
    t.push_back(g * 1e-9);
    held.push_back(value);
  }
  const std::vector<double> y = plant_response(p, 0, 0, t, held);
  std::normal_distribution<double> n(0, noise);
  std::vector<double> out;
  for (int64_t r : resp_at)
    out.push_back(y[std::lower_bound(grid.begin(), grid.end(), r) - grid.begin()] + n(rng));
  return out;
}

const Plant kRotation{PlantKind::FirstOrderDeadTime, 0.9, 0.35, 0.15};
const Plant kSpeed{PlantKind::FirstOrderDeadTime, 0.95, 0.5, 0.2};
const Plant kPan{PlantKind::IntegratorDeadTime, 1.0, 0.1, 0.15};

struct BaseLog {
  bool turn = true, drive = true;  // false: that command stays 0
  bool second_command = false;     // a safety filter's output too, typed by schema only
  bool odometry_only = false;
  double duration = 40;
  double odometry_period = 0.01;  // s
};

// The controller's VelocityCommand at 30 Hz (camera-paced, jittered) and the base's odometry
// (100 Hz unless told), both sampled at their own clocks.
std::string write_base_log(const std::string& name, const BaseLog& b) {
  std::mt19937_64 rng(7);
  const std::vector<int64_t> cmd_at = stamps(b.duration, 1.0 / 30, 0.007, 0.1, rng);
  const std::vector<int64_t> odom_at = stamps(b.duration, b.odometry_period, 0.0031, 0.05, rng);
  std::vector<double> w = steps(cmd_at, 0.6, false, rng), v = steps(cmd_at, 0.25, true, rng);
  if (!b.turn) std::fill(w.begin(), w.end(), 0.0);
  if (!b.drive) std::fill(v.begin(), v.end(), 0.0);
  const std::vector<double> wm = respond(kRotation, cmd_at, w, odom_at, 0.02, rng);
  const std::vector<double> vm = respond(kSpeed, cmd_at, v, odom_at, 0.005, rng);

  LogWriter log(tether_test::scratch_path(name));
  const uint16_t odom = log.typed("odom", "OdometryPose");
  if (!b.odometry_only) {
    const uint16_t cmd = log.typed("base.cmd", "VelocityCommand");
    const uint16_t safe = b.second_command ? log.typed("safety.cmd", "VelocityCommand", false) : 0;
    for (size_t i = 0; i < cmd_at.size(); ++i) {
      const int64_t t = kBoot + cmd_at[i];
      log.add(cmd, t, msgs::to_json(tether::VelocityCommand{v[i], w[i]}, t));
      if (b.second_command)
        log.add(safe, t + 1'000'000, msgs::to_json(tether::VelocityCommand{v[i], w[i]}, t));
    }
  }
  double theta = 0;
  for (size_t i = 0; i < odom_at.size(); ++i) {
    const int64_t t = kBoot + odom_at[i];
    theta += wm[i] * b.odometry_period;
    log.add(odom, t, msgs::to_json(tether::OdometryPose{0, 0, theta, vm[i], wm[i]}, t));
  }
  return log.close();
}

// The head: pan_tilt_pd's rate commands at 30 Hz, and the measured angles at 200 Hz, as a
// driver sends them to pan_tilt_pd's `state` input (PanTiltCommand) or, `joint_state`, in a
// message type tether has no codec for. `bad_message`: that joint state holds a string.
std::string write_head_log(const std::string& name, bool joint_state, int bad_message = 0) {
  std::mt19937_64 rng(3);
  const std::vector<int64_t> cmd_at = stamps(40, 1.0 / 30, 0.011, 0.1, rng);
  const std::vector<int64_t> state_at = stamps(40, 0.005, 0.0007, 0.05, rng);
  const std::vector<double> u = steps(cmd_at, 1.0, false, rng);
  const std::vector<double> angle = respond(kPan, cmd_at, u, state_at, 0.003, rng);
  LogWriter log(tether_test::scratch_path(name));
  const uint16_t cmd = log.typed("head.command", "PanTiltCommand");
  const uint16_t state = joint_state ? log.custom("head.state", "acme.HeadState")
                                     : log.typed("head.state", "PanTiltCommand");
  for (size_t i = 0; i < cmd_at.size(); ++i) {
    tether::PanTiltCommand c;
    c.pan_rate = u[i];
    c.rates = true;
    log.add(cmd, kBoot + cmd_at[i], msgs::to_json(c, kBoot + cmd_at[i]));
  }
  for (size_t i = 0; i < state_at.size(); ++i) {
    const int64_t t = kBoot + state_at[i];
    tether::PanTiltCommand measured;
    measured.pan = angle[i];
    nlohmann::json j = msgs::to_json(measured, t);
    if (joint_state)
      j = {{"timestamp", msgs::time_to_json(t)},
           {"position", {{"pan", angle[i]}, {"tilt", 0.0}}},
           {"moving", true}};
    if (static_cast<int>(i + 1) == bad_message) j["position"]["pan"] = "stuck";
    log.add(state, t, j);
  }
  return log.close();
}

const nlohmann::json* channel(const nlohmann::json& j, const std::string& name) {
  for (const auto& c : j["channels"])
    if (c["channel"] == name) return &c;
  return nullptr;
}

// Identified within 10% of the truth in tau and delay, 5% in K.
void expect_plant(const nlohmann::json& c, const Plant& truth) {
  EXPECT_NEAR(c["tau"].get<double>(), truth.tau, 0.1 * truth.tau) << c.dump();
  EXPECT_NEAR(c["delay"].get<double>(), truth.delay, 0.1 * truth.delay) << c.dump();
  EXPECT_NEAR(c["K"].get<double>(), truth.K, 0.05 * truth.K) << c.dump();
  EXPECT_GT(c["r_squared"].get<double>(), 0.9);
  EXPECT_LT(c["cost_after"].get<double>(), c["cost_before"].get<double>());
}

// Runs `fit gains` expecting exit code 2 and `message` on stderr.
void expect_error(const std::string& args, const std::string& message) {
  const std::string out = tether_test::scratch_path("x.yaml");
  const CliRun r = run_tether("fit gains " + args + " --out " + out);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos)
      << "expected: " << message << "\ngot: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "no gains file from bad input";
}

}  // namespace

TEST(GainsLog, AlignsAtTheResponseStampsWithTheCommandHeld) {
  LogWriter w(tether_test::scratch_path("align.mcap"));
  const uint16_t cmd = w.typed("base.cmd", "VelocityCommand");
  const uint16_t odom = w.typed("odom", "OdometryPose");
  // Commands every 25 ms from 0; odometry every 10 ms from -5 ms, k ns late (odometry 3
  // exactly on command 1's stamp: a command counts from its own stamp on).
  auto odom_ns = [](int k) { return -5'000'000 + k * 10'000'000LL + (k == 3 ? 0 : k); };
  for (int k = 0; k < 8; ++k) {
    const int64_t t = kBoot + k * 25'000'000LL;
    w.add(cmd, t, msgs::to_json(tether::VelocityCommand{0.1 * k, 1.0 + k}, t));
  }
  for (int k = 0; k < 20; ++k) {
    const int64_t t = kBoot + odom_ns(k);
    w.add(odom, t, msgs::to_json(tether::OdometryPose{0, 0, 0, -1.0 * k, 100.0 + k}, t));
  }
  std::vector<std::string> notes;
  const std::vector<ResponseLog> logs = read_response_logs({w.close()}, {}, &notes);
  EXPECT_TRUE(notes.empty());
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0].channel, Channel::Rotation);
  EXPECT_EQ(logs[0].source, "base.cmd:angular -> odom:angular_velocity.z");
  EXPECT_EQ(logs[1].channel, Channel::Speed);
  EXPECT_EQ(logs[1].source, "base.cmd:linear -> odom:linear_velocity.x");
  EXPECT_NEAR(logs[0].period_s, 0.025, 1e-12);  // the commands' step: the controller's period

  // Odometry 0 (at -5 ms) comes before any command: dropped. Odometry k holds the command of
  // floor(stamp / 25 ms). Commands 2 to 7 change between two odometry stamps: each adds a
  // sample at its own stamp without a response; command 1 shares odometry 3's stamp.
  struct Sample {
    int64_t ns;
    double rot_u, speed_u, rot_y, speed_y;
  };
  std::vector<Sample> expected;
  for (int k = 1; k < 20; ++k) {
    const int held = static_cast<int>(odom_ns(k) / 25'000'000);
    expected.push_back({odom_ns(k), 1.0 + held, 0.1 * held, 100.0 + k, -1.0 * k});
  }
  for (int c = 2; c < 8; ++c) expected.push_back({c * 25'000'000LL, 1.0 + c, 0.1 * c, NAN, NAN});
  std::sort(expected.begin(), expected.end(),
            [](const Sample& a, const Sample& b) { return a.ns < b.ns; });
  ASSERT_EQ(logs[0].t.size(), expected.size());
  ASSERT_EQ(logs[1].t.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const Sample& e = expected[i];
    EXPECT_EQ(logs[0].t[i], static_cast<double>(e.ns - odom_ns(1)) * 1e-9) << i;
    EXPECT_EQ(logs[0].u[i], e.rot_u) << i;
    EXPECT_EQ(logs[1].u[i], e.speed_u) << i;
    if (std::isnan(e.rot_y)) {
      EXPECT_TRUE(std::isnan(logs[0].y[i]) && std::isnan(logs[1].y[i])) << i;
    } else {
      EXPECT_EQ(logs[0].y[i], e.rot_y) << i;
      EXPECT_EQ(logs[1].y[i], e.speed_y) << i;
    }
    EXPECT_EQ(logs[1].t[i], logs[0].t[i]) << i;
  }
  EXPECT_EQ(logs[0].u[2], 2.0);  // odometry 3 sits on command 1's stamp: it holds command 1
  // ns kept: kBoot in double seconds would lose them.
  EXPECT_NEAR(logs[0].t.back(), 0.180000018, 1e-15);
}

TEST(GainsLogCli, DelayDoesNotDependOnTheOdometryRate) {
  // At 20 Hz odometry a command change is seen up to 50 ms late at the next odometry stamp;
  // its own sample keeps the identified delay on the truth.
  BaseLog b;
  b.odometry_period = 0.05;
  b.duration = 60;
  const std::string log = write_base_log("slow_odometry.mcap", b);
  const CliRun r = run_tether("fit gains " + log + " --out " + tether_test::scratch_path("g.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = r.last();
  const nlohmann::json* rot = channel(j, "rotation");
  const nlohmann::json* speed = channel(j, "speed");
  ASSERT_TRUE(rot && speed) << j.dump();
  expect_plant(*rot, kRotation);
  expect_plant(*speed, kSpeed);
  std::printf("20 Hz odometry: rotation delay %.4f s (truth %.2f), speed delay %.4f s "
              "(truth %.2f)\n",
              (*rot)["delay"].get<double>(), kRotation.delay, (*speed)["delay"].get<double>(),
              kSpeed.delay);
}

TEST(GainsLogCli, BaseLogGivesRotationAndSpeed) {
  const std::string log = write_base_log("base.mcap", {});
  const std::string out = tether_test::scratch_path("gains.yaml");
  const CliRun r = run_tether("fit gains " + log + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = r.last();
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"channels", "out", "seconds"}));
  ASSERT_EQ(j["channels"].size(), 2u);
  const nlohmann::json* rot = channel(j, "rotation");
  const nlohmann::json* speed = channel(j, "speed");
  ASSERT_TRUE(rot && speed) << j.dump();
  expect_plant(*rot, kRotation);
  expect_plant(*speed, kSpeed);
  EXPECT_NE(r.err.find("(base.cmd:angular -> odom:angular_velocity.z)"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("note:"), std::string::npos) << r.err;  // complete log, both axes move
  // The controllers read the fitted gains.
  const auto g = tether::control::GainsFile::load_yaml(out);
  EXPECT_TRUE(g.pan.present && g.tilt.present && g.rotation.present && g.speed.present);
  EXPECT_DOUBLE_EQ(g.rotation.kp, (*rot)["gains"]["kp"].get<double>());
  EXPECT_DOUBLE_EQ(g.speed.ki, (*speed)["gains"]["ki"].get<double>());

  // --channel takes one of the detected channels.
  const CliRun one = run_tether("fit gains " + log + " --channel speed --out " + out);
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(one.last()["channels"].size(), 1u);
  EXPECT_EQ(one.last()["channels"][0]["channel"], "speed");
}

TEST(GainsLogCli, ConstantAxisIsSkippedWithANote) {
  BaseLog turning;
  turning.drive = false;
  const std::string log = write_base_log("turning.mcap", turning);
  const CliRun r = run_tether("fit gains " + log + " --out " + tether_test::scratch_path("g.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.last()["channels"].size(), 1u);
  expect_plant(r.last()["channels"][0], kRotation);
  EXPECT_EQ(r.last()["channels"][0]["channel"], "rotation");
  EXPECT_NE(r.err.find("note: " + log + ": speed skipped: its command (base.cmd:linear -> "
                       "odom:linear_velocity.x) is 0.0 throughout"),
            std::string::npos)
      << r.err;
  // Asked for by name, a constant axis is an error, as in CSV logs.
  expect_error(log + " --channel speed",
               log + ": channel 'speed' (base.cmd:linear -> odom:linear_velocity.x): the command "
                     "never changes");
  BaseLog still;
  still.drive = still.turn = false;
  const std::string parked = write_base_log("parked.mcap", still);
  expect_error(parked, "error: " + parked + ": nothing to identify: the commands of rotation");
}

TEST(GainsLogCli, PanFromNamedStreamsMixedWithCsv) {
  const std::string csv = tether_test::scratch_path("rotation.csv");
  ASSERT_EQ(run_tether("fit simulate --channel rotation --K 0.9 --tau 0.3 --delay 0.12 "
                       "--duration 40 --noise 0.01 --out " + csv).code, 0);
  const std::string out = tether_test::scratch_path("head.yaml");
  // The driver's state as pan_tilt_pd reads it, the command's field from its type; and a
  // joint state of another tool's type, both fields named.
  const std::string state_log = write_head_log("head.mcap", false);
  const std::string joint_log = write_head_log("joint.mcap", true);
  struct Run {
    std::string log, command, response, source;
  };
  for (const Run& run :
       {Run{state_log, "head.command", "head.state:pan", "head.command:pan_rate -> head.state:pan"},
        Run{joint_log, "head.command:pan_rate", "head.state:position.pan",
            "head.command:pan_rate -> head.state:position.pan"}}) {
    const CliRun r = run_tether("fit gains " + run.log + " " + csv + " --channel pan --command " +
                                run.command + " --response " + run.response + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = r.last();
    ASSERT_EQ(j["channels"].size(), 2u) << j.dump();
    const nlohmann::json* pan = channel(j, "pan");
    ASSERT_TRUE(pan && channel(j, "rotation")) << j.dump();
    EXPECT_EQ((*pan)["plant"], "integrator_dead_time");
    expect_plant(*pan, kPan);
    EXPECT_NE(r.err.find("(" + run.source + ")"), std::string::npos) << r.err;
    const auto g = tether::control::GainsFile::load_yaml(out);
    EXPECT_DOUBLE_EQ(g.pan.kp, (*pan)["gains"]["kp"].get<double>());
    EXPECT_DOUBLE_EQ(g.pan.kd, (*pan)["gains"]["kd"].get<double>());
  }
}

TEST(GainsLogCli, TruncatedLogFitsItsReadablePart) {
  const std::string log = write_base_log("cut.mcap", {});
  fs::resize_file(log, fs::file_size(log) * 6 / 10);  // killed mid-run: no summary, cut message
  const CliRun r = run_tether("fit gains " + log + " --out " + tether_test::scratch_path("g.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note: " + log + ": truncated log: read "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; fitting its readable part"), std::string::npos) << r.err;
  const nlohmann::json j = r.last();
  ASSERT_EQ(j["channels"].size(), 2u);
  expect_plant(*channel(j, "rotation"), kRotation);
}

TEST(GainsLogCli, ChannelDetectionErrorsListWhatIsThere) {
  BaseLog odometry;
  odometry.odometry_only = true;
  const std::string no_cmd = write_base_log("no_cmd.mcap", odometry);
  expect_error(no_cmd, "error: " + no_cmd + ": no VelocityCommand channel (the base's commands); "
                       "its topics: odom (OdometryPose); record it, or name the streams with "
                       "--command TOPIC[:FIELD] --response TOPIC[:FIELD] --channel");
  BaseLog two;
  two.second_command = true;
  const std::string several = write_base_log("two_cmd.mcap", two);
  expect_error(several, "error: " + several + ": several VelocityCommand channels (base.cmd, "
                        "safety.cmd); pick one with --command TOPIC[:FIELD]");
  // Picking one by topic: fields follow from the types (safety.cmd is typed by its schema).
  const CliRun r = run_tether("fit gains " + several + " --channel rotation --command safety.cmd "
                              "--response odom --out " + tether_test::scratch_path("g.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  expect_plant(r.last()["channels"][0], kRotation);
  EXPECT_NE(r.err.find("(safety.cmd:angular -> odom:angular_velocity.z)"), std::string::npos)
      << r.err;
  // Head channels cannot be detected.
  const std::string head = write_head_log("head_auto.mcap", true);
  expect_error(head + " --channel pan", head + ": pan: the head's measured angle has no message "
                                        "type of its own, so name its streams");
  expect_error(head, head + ": no VelocityCommand channel (the base's commands); its topics: "
                           "head.command (PanTiltCommand), head.state (schema acme.HeadState)");
}

TEST(GainsLogCli, SelectionErrorsNameFileTopicAndField) {
  const std::string base = write_base_log("sel.mcap", {});
  const std::string sel = base + " --channel rotation";
  expect_error(sel + " --command nope --response odom",
               "error: " + base + ": --command topic 'nope' is not in the log; its topics: "
                                  "odom (OdometryPose), base.cmd (VelocityCommand); give "
                                  "--command TOPIC[:FIELD] with one of them");
  expect_error(sel + " --command base.cmd --response odom:angular_velocity.q",
               "error: " + base + ": --response topic 'odom' has no field "
                                  "'angular_velocity.q'; fields of its first message: ");
  expect_error(sel + " --command base.cmd --response odom:angular_velocity.q",
               "angular_velocity.z");  // the list holds the right one
  expect_error(sel + " --command base.cmd --response odom:angular_velocity.q",
               "; give --response odom:FIELD with one of them");
  expect_error(sel + " --command base.cmd:pose --response odom",
               "error: " + base + ": --command topic 'base.cmd' has no field 'pose'");
  expect_error(sel + " --command base.cmd:angular --response odom:frame_id",
               "--response topic 'odom' message 1 (sequence 0): field 'frame_id' is \"odom\", "
               "not a finite number");
  expect_error(base + " --command base.cmd --response odom",
               "--command and --response need --channel");
  expect_error(base + " --command base.cmd --channel rotation", "--command without --response");

  const std::string head = write_head_log("bad_head.mcap", true, 5);
  const std::string pan = head + " --channel pan --command head.command";
  expect_error(pan + " --response head.state:position.pan",
               "error: " + head + ": --response topic 'head.state' message 5 (sequence 4): field "
                                  "'position.pan' is \"stuck\", not a finite number");
  expect_error(pan + " --response head.state",
               "error: " + head + ": --response topic 'head.state' (no tether type) has no "
                                  "default field for pan; fields of its first message: "
                                  "position.pan, position.tilt, timestamp.nsec, timestamp.sec; "
                                  "give --response head.state:FIELD with one of them");
  // A command type's angle is a target, not a measurement: no default for a response.
  expect_error(pan + " --response head.command",
               "--response topic 'head.command' (PanTiltCommand) has no default field for pan");
}
