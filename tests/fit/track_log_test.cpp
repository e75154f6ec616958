// Tracks from tether's MCAP logs: the Target stream written by the recorder's writer, misses
// included, the choice among several Target channels, and damaged files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <tether/json_messages.hpp>
#include <tether/json_schemas.hpp>

#include "cv_simulator.hpp"
#include "kalman_fit.hpp"
#include "mcap_writer.hpp"
#include "scratch.hpp"
#include "track_readers.hpp"

using namespace tether::fit;
namespace rec = tether::record;
namespace msgs = tether::msgs;

namespace {

// Writes a simulated track as the detector's Target stream, plus a filtered stream.
std::string write_log(const TrackSet& data, const std::string& name, bool second_channel) {
  const std::string path = tether_test::scratch_path(name);
  rec::McapWriter w(path);
  const uint16_t schema = w.add_schema("tether.Target", "jsonschema", msgs::schema_text("tether.Target"));
  const uint16_t det = w.add_channel(schema, "det.target", "json", {{"tether_type", "Target"}});
  const uint16_t kf = second_channel
                          ? w.add_channel(schema, "kf.target", "json", {{"tether_type", "Target"}})
                          : 0;
  uint32_t seq = 0;
  for (const Detection& d : data.tracks[0].steps) {
    tether::Target t;
    t.present = d.present;
    t.center = {d.z(0), d.z(1)};
    t.id = 3;
    const int64_t stamp = 1'700'000'000'000'000'000LL + static_cast<int64_t>(std::llround(d.t * 1e9));
    w.write_message(det, seq, stamp, stamp, msgs::to_json(t, stamp).dump());
    if (second_channel) {
      t.present = true;
      w.write_message(kf, seq, stamp, stamp, msgs::to_json(t, stamp).dump());
    }
    ++seq;
  }
  w.close();
  return path;
}

TrackSet simulated() {
  CvSimulation s;
  s.samples = 3000;
  s.miss = 0.1;
  s.seed = 4;
  return simulate_cv(s);
}

}  // namespace

TEST(TrackLog, ReadsTheTargetStreamWithMisses) {
  const TrackSet sim = simulated();
  const std::string path = write_log(sim, "tether_fit_log.mcap", false);
  EXPECT_EQ(sniff_track_format(path), TrackFormat::Mcap);
  const TrackSet log = read_tracks({path});
  ASSERT_EQ(log.tracks.size(), 1u);
  ASSERT_EQ(log.tracks[0].steps.size(), sim.tracks[0].steps.size());
  EXPECT_EQ(log.detections(), sim.detections());
  const Detection& a = log.tracks[0].steps[10];
  const Detection& b = sim.tracks[0].steps[10];
  EXPECT_EQ(a.present, b.present);
  EXPECT_NEAR(a.t - log.tracks[0].steps[0].t, b.t, 1e-9);
  if (a.present) {
    EXPECT_EQ(a.z, b.z);  // the log's doubles round-trip exactly
  }
  // Fitting from the log equals fitting from the simulation (stamps rounded to ns).
  const KalmanFitResult from_log = fit_kalman(normalise_tracks(log, 2.0));
  const KalmanFitResult direct = fit_kalman(normalise_tracks(sim, 2.0));
  EXPECT_NEAR(from_log.model.q(0), direct.model.q(0), 1e-3 * direct.model.q(0));
  EXPECT_NEAR(from_log.model.R(1, 1), direct.model.R(1, 1), 1e-4 * direct.model.R(1, 1));
}

TEST(TrackLog, LogTimesSpanningMoreThan2To63NanosecondsAreNotASignedOverflow) {
  // Seen while fuzzing the MCAP reader (tests/fuzz/regressions/mcap_reader/): stamps 1 and
  // 2^63 ns were subtracted as int64_t, undefined behaviour (UBSan: signed integer overflow).
  const std::string path = tether_test::scratch_path("tether_fit_span.mcap");
  {
    rec::McapWriter w(path);
    const uint16_t schema =
        w.add_schema("tether.Target", "jsonschema", msgs::schema_text("tether.Target"));
    const uint16_t det = w.add_channel(schema, "det.target", "json", {{"tether_type", "Target"}});
    tether::Target t;
    t.present = true;
    t.center = {1, 2};
    for (const uint64_t stamp : {uint64_t{1}, uint64_t{1} << 63})
      w.write_message(det, 0, stamp, stamp, msgs::to_json(t, 1).dump());
  }
  const TrackSet s = read_track_log(path);
  ASSERT_EQ(s.tracks.size(), 1u);
  ASSERT_EQ(s.tracks[0].steps.size(), 2u);
  EXPECT_DOUBLE_EQ(s.tracks[0].steps[1].t, static_cast<double>((uint64_t{1} << 63) - 1) * 1e-9);
}

TEST(TrackLog, SeveralTargetChannelsNeedATopic) {
  const std::string path = write_log(simulated(), "tether_fit_two.mcap", true);
  try {
    read_tracks({path});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ": the log has several Target channels (det.target, kf.target)"),
              std::string::npos) << m;
    EXPECT_NE(m.find("--topic"), std::string::npos);
  }
  InputOptions o;
  o.log.topic = "det.target";
  EXPECT_EQ(read_tracks({path}, o).detections(), simulated().detections());
  o.log.topic = "nope";
  EXPECT_THROW(read_tracks({path}, o), InputError);
}

TEST(TrackLog, TruncatedLogGivesItsReadablePart) {
  const std::string path = write_log(simulated(), "tether_fit_cut.mcap", false);
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  const TrackSet part = read_tracks({path});
  ASSERT_EQ(part.tracks.size(), 1u);
  EXPECT_GT(part.tracks[0].steps.size(), 1000u);
  EXPECT_LT(part.tracks[0].steps.size(), 3000u);
}
