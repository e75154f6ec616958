// `tether fit` on input that used to pass silently or confuse it (the "Reliability" issue):
// degenerate fits (positions that never change, noiseless lines, a response that does not
// follow its command) are refused with what and why, exit 2 and no file written; damaged and
// cut logs say what was read and what was not; a CSV with a byte order mark, values that
// overflow the fit, and a log cut inside its magic each get a clear FILE:LINE error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include <tether/json_messages.hpp>
#include <tether/json_schemas.hpp>

#include "cli_run.hpp"
#include "cv_simulator.hpp"
#include "kalman_fit.hpp"
#include "mcap_format.hpp"
#include "mcap_reader.hpp"
#include "mcap_writer.hpp"
#include "scratch.hpp"
#include "track_readers.hpp"

using namespace tether::fit;
namespace rec = tether::record;
namespace msgs = tether::msgs;
namespace fs = std::filesystem;
using tether_test::CliRun;
using tether_test::run_tether;
using tether_test::scratch_path;

namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string p = scratch_path(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// `track,t,x,y` rows of `tracks` tracks of `n` steps each, positions from f(track, k).
template <typename F>
std::string tracks_csv(int tracks, int n, F f) {
  std::ostringstream s;
  s.precision(17);
  s << "track,t,x,y\n";
  for (int tr = 0; tr < tracks; ++tr)
    for (int k = 0; k < n; ++k) {
      const auto [x, y] = f(tr, k);
      s << tr << "," << 0.1 * k << "," << x << "," << y << "\n";
    }
  return s.str();
}

// `fit kalman FILE --out MODEL`: exit 2, the message, and no model written.
void expect_refused(const std::string& data, const std::string& message,
                    const std::string& extra = "") {
  const std::string model = scratch_path("refused.yaml");
  fs::remove(model);
  const CliRun r = run_tether("fit kalman " + data + " " + extra + " --out " + model);
  EXPECT_EQ(r.code, 2) << r.err << r.out;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(model)) << "a model was written: " << tether_test::slurp(model);
  // Ceres' own glog lines never reach the user.
  EXPECT_EQ(r.err.find("Logging before InitGoogleLogging"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(".cc:"), std::string::npos) << r.err;
}

// A tether log of simulated detections (the recorder's writer and codec), one Target channel,
// unchunked (flush: true, as small logs are written): the cut and flipped-byte cases are about
// that layout; DamagedChunkedLogFitsOnlyThePartBeforeTheDamage covers chunks.
std::string write_target_log(const std::string& name, int samples, uint64_t seed = 4) {
  CvSimulation sim;
  sim.samples = samples;
  sim.miss = 0.05;
  sim.seed = seed;
  const TrackSet data = simulate_cv(sim);
  const std::string path = scratch_path(name);
  rec::McapWriterOptions unchunked;
  unchunked.flush_each_message = true;
  rec::McapWriter w(path, unchunked);
  const uint16_t schema =
      w.add_schema("tether.Target", "jsonschema", msgs::schema_text("tether.Target"));
  const uint16_t det = w.add_channel(schema, "det.target", "json", {{"tether_type", "Target"}});
  uint32_t seq = 0;
  for (const Detection& d : data.tracks[0].steps) {
    tether::Target t;
    t.present = d.present;
    t.center = {d.z(0), d.z(1)};
    t.id = 3;
    const int64_t stamp = 1'700'000'000'000'000'000LL + std::llround(d.t * 1e9);
    w.write_message(det, seq++, stamp, stamp, msgs::to_json(t, stamp).dump());
  }
  w.close();
  return path;
}

// Changes one digit of the x position in message `k`'s JSON: still valid JSON, another value.
void flip_digit_of_message(const std::string& path, size_t k) {
  std::string bytes = tether_test::slurp(path);
  const rec::McapReader r(path);
  const rec::McapMessageRef& m = r.messages().at(k);
  const std::string data = bytes.substr(m.data_offset, m.data_size);
  const size_t x = data.find("\"x\":");
  ASSERT_NE(x, std::string::npos) << data;
  size_t digit = x + 4;
  while (digit < data.size() && !std::isdigit(static_cast<unsigned char>(data[digit]))) ++digit;
  ASSERT_LT(digit, data.size());
  char& c = bytes[m.data_offset + digit];
  c = c == '7' ? '2' : '7';
  tether_test::spit(path, bytes);
}

}  // namespace

// --- 1. degenerate fits -------------------------------------------------------------------

TEST(FitKalmanDegenerate, PositionsThatNeverChangeAreRefused) {
  // Before: exit 0 and `r: [2.7e-321, 2.7e-321]` in the model file.
  const std::string csv =
      write("still.csv", tracks_csv(3, 50, [](int tr, int) { return std::pair{100.0 + tr, 200.0}; }));
  expect_refused(csv, "error: " + csv + ": degenerate fit, no model written: the positions never "
                      "change: every track stays where it starts, in x and y");
  // One axis only.
  const std::string flat_y = write("flat_y.csv", tracks_csv(3, 200, [](int tr, int k) {
    return std::pair{100.0 + tr + std::sin(0.7 * k) * 3 + ((k * 7919) % 13) * 0.1, 50.0};
  }));
  expect_refused(flat_y, "the y positions never change within any track, so y's noise cannot be "
                         "fitted (ry would go to 0)");
}

TEST(FitKalmanDegenerate, NoiselessStraightLinesAreRefused) {
  const std::string csv = write("lines.csv", tracks_csv(3, 50, [](int tr, int k) {
    return std::pair{100.0 + tr + 2.0 * k, 200.0 - 3.0 * k};
  }));
  expect_refused(csv, "the x positions of every track lie exactly on a straight line at constant "
                      "speed");
}

TEST(FitKalmanDegenerate, TinyButRealEstimatesAreNotRefused) {
  // Random acceleration with (next to) no measurement noise: r comes out tiny (1e-11 and 6e-5
  // px^2 here) but the model is usable, and it is far above the floor: not refused.
  const std::string csv = scratch_path("no_r.csv"), model = scratch_path("no_r.yaml");
  ASSERT_EQ(run_tether("fit simulate --q 2000,1000 --r 1e-30,1e-30 --samples 3000 --seed 3 --out " + csv).code, 0);
  const CliRun r = run_tether("fit kalman " + csv + " --out " + model);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(r.last()["r"][0].get<double>(), 1e-3);
  EXPECT_NEAR(r.last()["q"][0].get<double>(), 2000, 400);
  EXPECT_TRUE(fs::exists(model));
}

TEST(FitKalmanDegenerate, CorrelationOfROneIsRefusedWithFullR) {
  // x and y carry the same measurement noise: R's correlation goes to 1 with --full-r, while the
  // diagonal fit of the same data is fine.
  CvSimulation sim;
  sim.samples = 3000;
  sim.seed = 8;
  sim.R = Eigen::Vector2d(1e-30, 1e-30).asDiagonal();  // the true paths, random acceleration
  const TrackSet data = simulate_cv(sim);
  std::ostringstream s;
  s.precision(17);
  s << "track,t,x,y\n";
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0, 3);
  for (const Detection& d : data.tracks[0].steps) {
    const double e = noise(rng);  // one measurement error on both axes
    s << "1," << d.t << "," << d.z(0) + e << "," << d.z(1) + e << "\n";
  }
  const std::string csv = write("same_noise.csv", s.str());
  expect_refused(csv, "the x-y correlation of R goes to", "--full-r");
}

TEST(FitKalmanDegenerate, LibraryRefusesToo) {
  TrackSet still;
  Track t;
  t.file = "mem";
  t.name = "mem:1";
  for (int k = 0; k < 20; ++k) {
    Detection d;
    d.t = 0.1 * k;
    d.z = {1, 2};
    d.line = k + 2;
    t.steps.push_back(d);
  }
  still.tracks.push_back(t);
  try {
    fit_kalman(still);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mem: degenerate fit"), std::string::npos) << e.what();
  }
}

TEST(FitGainsDegenerate, ResponseThatDoesNotFollowTheCommandIsRefused) {
  const std::string log = scratch_path("rot.csv");
  ASSERT_EQ(run_tether("fit simulate --channel rotation --K 0.9 --tau 0.3 --delay 0.12 "
                       "--duration 40 --noise 0.01 --out " + log).code, 0);
  // The same commands with a response that never changes, and one of pure noise.
  std::ifstream in(log);
  std::string line, flat = "", noise = "";
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 0.05);
  std::getline(in, line);
  flat = noise = line + "\n";
  while (std::getline(in, line)) {
    const size_t last = line.rfind(',');
    flat += line.substr(0, last) + ",0.25\n";
    std::ostringstream v;
    v.precision(17);
    v << n(rng);
    noise += line.substr(0, last) + "," + v.str() + "\n";
  }
  const std::string out = scratch_path("degenerate_gains.yaml");
  for (const auto& [name, text, message] :
       {std::tuple{"flat_response.csv", flat, "the response never changes (it is 0.25 throughout)"},
        std::tuple{"noise_response.csv", noise, "degenerate identification, no gains written"}}) {
    const std::string p = write(name, text);
    fs::remove(out);
    const CliRun r = run_tether("fit gains " + p + " --out " + out);
    EXPECT_EQ(r.code, 2) << r.err << r.out;
    EXPECT_NE(r.err.find("error: " + p + ": channel 'rotation': "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(r.err.find(".cc:"), std::string::npos) << r.err;  // no Ceres log lines
  }
}

TEST(FitGainsDegenerate, DelayAtItsBoundIsRefused) {
  const std::string log = scratch_path("late.csv");
  ASSERT_EQ(run_tether("fit simulate --channel rotation --K 0.9 --tau 0.2 --delay 0.6 "
                       "--duration 40 --noise 0.01 --out " + log).code, 0);
  const std::string out = scratch_path("late.yaml");
  fs::remove(out);
  const CliRun r = run_tether("fit gains " + log + " --max-delay 0.3 --out " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the delay is at its upper bound 0.3 s (--max-delay)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  // With room for it, the same log fits.
  const CliRun ok = run_tether("fit gains " + log + " --out " + out);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_NEAR(ok.last()["channels"][0]["delay"].get<double>(), 0.6, 0.06);
}

// --- 2. damaged and cut logs ---------------------------------------------------------------

TEST(FitKalmanLogs, CutEndFitsTheReadablePartAndSaysSo) {
  const std::string log = write_target_log("cut_targets.mcap", 3000);
  const rec::McapReader whole(log);
  fs::resize_file(log, fs::file_size(log) * 6 / 10);  // killed mid-run: no summary, cut message
  const std::string model = scratch_path("cut.yaml"), report = scratch_path("cut_report.txt");
  const CliRun r = run_tether("fit kalman " + log + " --out " + model + " --report " + report);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string note_start = "note: " + log + ": truncated log: read ";
  EXPECT_NE(r.err.find(note_start), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(file ends inside a Message record at byte"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("; fitting its readable part"), std::string::npos) << r.err;
  EXPECT_NE(tether_test::slurp(report).find(note_start), std::string::npos);
  const auto j = r.last();
  ASSERT_TRUE(j.contains("notes")) << j.dump();
  EXPECT_NE(j["notes"][0].get<std::string>().find("truncated log: read "), std::string::npos);
  EXPECT_LT(j["samples"].get<int>(), 2000);
  EXPECT_GT(j["samples"].get<int>(), 1000);
  EXPECT_TRUE(fs::exists(model));
}

TEST(FitKalmanLogs, FlippedByteInAnUnchunkedLogIsRefused) {
  // A digit of one message changed: valid JSON, another position. Before: exit 0, no note,
  // the damaged value fitted. The data section CRC catches it but cannot say which message.
  const std::string log = write_target_log("flipped_targets.mcap", 2000);
  flip_digit_of_message(log, 1200);
  const std::string model = scratch_path("flipped.yaml");
  fs::remove(model);
  const CliRun r = run_tether("fit kalman " + log + " --out " + model);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("error: " + log + ": damaged log: corrupt DataEnd record at byte "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("data section CRC mismatch"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not fitting it"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(model));

  // fit gains takes the same care (before: it fitted the damaged log with a "truncated" note).
  const CliRun g = run_tether("fit gains " + log + " --out " + scratch_path("g.yaml"));
  EXPECT_EQ(g.code, 2);
  EXPECT_NE(g.err.find("damaged log: corrupt DataEnd record"), std::string::npos) << g.err;
}

TEST(FitKalmanLogs, DamagedChunkedLogFitsOnlyThePartBeforeTheDamage) {
  // Chunks with CRCs, as other writers make them; the second chunk's bytes are damaged.
  using namespace rec::mcap;
  CvSimulation sim;
  sim.samples = 3000;
  sim.seed = 11;
  const TrackSet data = simulate_cv(sim);
  const std::vector<Detection>& steps = data.tracks[0].steps;
  auto message = [&](size_t i) {
    tether::Target t;
    t.present = steps[i].present;
    t.center = {steps[i].z(0), steps[i].z(1)};
    t.id = 1;
    const int64_t stamp = 1'000'000'000 + std::llround(steps[i].t * 1e9);
    RecordBuilder m;
    m.u16(3);
    m.u32(static_cast<uint32_t>(i));
    m.u64(static_cast<uint64_t>(stamp));
    m.u64(static_cast<uint64_t>(stamp));
    const std::string json = msgs::to_json(t, stamp).dump();
    m.bytes(json.data(), json.size());
    return m.record(kMessage);
  };
  auto chunk = [](const std::string& records, bool damage) {
    RecordBuilder c;
    c.u64(0);
    c.u64(0);
    c.u64(records.size());
    c.u32(crc32_update(0, records.data(), records.size()));
    c.str("");
    c.u64(records.size());
    std::string stored = records;
    if (damage) stored[stored.size() / 2] ^= 0x01;
    c.bytes(stored.data(), stored.size());
    return c.record(kChunk);
  };
  RecordBuilder schema, channel, header, end, footer;
  schema.u16(1);
  schema.str("tether.Target");
  schema.str("jsonschema");
  schema.str(msgs::schema_text("tether.Target"));
  channel.u16(3);
  channel.u16(1);
  channel.str("det.target");
  channel.str("json");
  channel.string_map({{"tether_type", "Target"}});
  header.str("");
  header.str("chunked writer");
  end.u32(0);
  footer.u64(0);
  footer.u64(0);
  footer.u32(0);
  std::string first = schema.record(kSchema) + channel.record(kChannel), second, third;
  for (size_t i = 0; i < 1000; ++i) first += message(i);
  for (size_t i = 1000; i < 2000; ++i) second += message(i);
  for (size_t i = 2000; i < steps.size(); ++i) third += message(i);
  const std::string magic(reinterpret_cast<const char*>(kMagic), kMagicSize);
  const std::string log =
      write("damaged_chunked.mcap", magic + header.record(kHeader) + chunk(first, false) +
                                        chunk(second, true) + chunk(third, false) +
                                        end.record(kDataEnd) + footer.record(kFooter) + magic);
  const std::string model = scratch_path("chunked.yaml"), report = scratch_path("chunked_report.txt");
  const CliRun r = run_tether("fit kalman " + log + " --out " + model + " --report " + report);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note: " + log + ": damaged log: corrupt Chunk record at byte "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("chunk CRC mismatch"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fitting only the 1000 messages before the damage"), std::string::npos)
      << r.err;
  EXPECT_NE(tether_test::slurp(report).find("fitting only the 1000 messages"), std::string::npos);
  int detections = 0;
  for (size_t i = 0; i < 1000; ++i) detections += steps[i].present;
  EXPECT_EQ(r.last()["samples"].get<int>(), detections);
}

// --- 5. small ones -------------------------------------------------------------------------

TEST(FitInputs, CsvWithAByteOrderMarkIsRead) {
  // Before: "missing column 'track' ... got \xEF\xBB\xBFtrack,t,x,y".
  const std::string plain = scratch_path("plain.csv");
  ASSERT_EQ(run_tether("fit simulate --samples 2000 --seed 2 --out " + plain).code, 0);
  const std::string bom = write("bom.csv", "\xEF\xBB\xBF" + tether_test::slurp(plain));
  const CliRun a = run_tether("fit kalman " + plain + " --out " + scratch_path("plain.yaml"));
  const CliRun b = run_tether("fit kalman " + bom + " --out " + scratch_path("bom.yaml"));
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.last()["q"], b.last()["q"]);
  EXPECT_EQ(a.last()["r"], b.last()["r"]);
  // And the gains' CSV.
  const std::string g = scratch_path("gains_plain.csv");
  ASSERT_EQ(run_tether("fit simulate --channel speed --duration 30 --out " + g).code, 0);
  const std::string gb = write("gains_bom.csv", "\xEF\xBB\xBF" + tether_test::slurp(g));
  const CliRun c = run_tether("fit gains " + gb + " --out " + scratch_path("gb.yaml"));
  EXPECT_EQ(c.code, 0) << c.err;
}

TEST(FitInputs, OverflowingValuesNameFileLineAndColumnWithoutCeresLogLines) {
  // Finite values whose squares overflow. Before: "error: q must be finite and >= 0, got
  // [inf, ...]" after glog's "W... line_search_minimizer.cc:127] Terminating: ...".
  std::ostringstream s;
  s << "track,t,x,y\n";
  for (int k = 0; k < 50; ++k) s << "1," << 0.1 * k << "," << (k % 3) * 1e200 << "," << k % 5 << "\n";
  const std::string csv = write("huge.csv", s.str());
  expect_refused(csv, "error: " + csv + ":3: column 'x': '1e+200' is too large");
  // Out of double range altogether: already a FILE:LINE error; still so.
  const std::string inf = write("inf.csv", "track,t,x,y\n1,0,1,2\n1,0.1,1e400,2\n");
  expect_refused(inf, inf + ":3: column 'x': '1e400' is not a finite number");
  // ETH text and gains CSVs likewise.
  const std::string eth = write("huge.txt", "0 1 1e300 2\n6 1 1 2\n");
  expect_refused(eth, eth + ":1: column 3 (x): '1e300' is too large");
  const std::string gains = write("huge_gains.csv", "t,command,response\n0,1,0\n0.1,1e60,0\n");
  const CliRun r = run_tether("fit gains " + gains + " --channel speed --out " + scratch_path("h.yaml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(gains + ":3: column 'command': '1e60' is too large"), std::string::npos) << r.err;
}

TEST(FitInputs, LogCutInsideItsMagicIsNamedAsSuch) {
  // Before: read as ETH text, "expected at least 4 columns 'frame id x y', got 1"; fit gains:
  // "missing column 't'".
  const std::string magic(reinterpret_cast<const char*>(rec::mcap::kMagic), rec::mcap::kMagicSize);
  for (size_t n = 1; n < magic.size(); ++n) {
    const std::string p = write("cut_magic.mcap", magic.substr(0, n));
    const std::string message = p + ": truncated log: the file ends inside its MCAP magic (" +
                                std::to_string(n) + " of 8 bytes), so it holds no messages";
    expect_refused(p, message);
    const CliRun g = run_tether("fit gains " + p + " --channel pan --out " + scratch_path("m.yaml"));
    EXPECT_EQ(g.code, 2);
    EXPECT_NE(g.err.find(message), std::string::npos) << g.err;
  }
}
