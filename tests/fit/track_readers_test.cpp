// Readers of the fit's input formats: CSV tracks with misses, the ETH/UCY trajectory files of
// ../shared/data, and the errors for bad files (each names the file and the line).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "scratch.hpp"
#include "track_readers.hpp"

using namespace tether::fit;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = tether_test::scratch_path(name);
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError thrown by reading `path`, or "" when none is thrown.
std::string read_error(const std::string& path) {
  try {
    read_tracks({path});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kEth = std::string(TETHER_SHARED_DATA) + "/trajectories/biwi_eth.txt";
const std::string kUcy = std::string(TETHER_SHARED_DATA) + "/trajectories/students001.txt";

}  // namespace

TEST(TrackCsv, ReadsTracksMissesAndAnyRowOrder) {
  const std::string p = write_temp("ok.csv",
                                   "track,t,x,y,confidence\n"
                                   "a,0.0,1,2,0.9\n"
                                   "b,0.0,10,20,0.9\n"
                                   "a,0.2,3,4,0.9\n"
                                   "a,0.1,,,0\n"
                                   "b,0.1,11,21,0.8\n");
  EXPECT_EQ(sniff_track_format(p), TrackFormat::Csv);
  const TrackSet s = normalise_tracks(read_tracks({p}), 2.0);
  ASSERT_EQ(s.tracks.size(), 2u);
  const Track& a = s.tracks[0];
  ASSERT_EQ(a.steps.size(), 3u);
  EXPECT_DOUBLE_EQ(a.steps[1].t, 0.1);
  EXPECT_FALSE(a.steps[1].present);
  EXPECT_EQ(a.steps[1].line, 5);
  EXPECT_EQ(a.steps[2].z, Eigen::Vector2d(3, 4));
  EXPECT_EQ(s.detections(), 4);
}

TEST(TrackCsv, SplitsTracksAtLongGaps) {
  const std::string p = write_temp("gap.csv", "track,t,x,y\n1,0,0,0\n1,1,1,1\n1,1.5,,\n1,5,2,2\n1,6,3,3\n");
  const TrackSet s = normalise_tracks(read_tracks({p}), 2.0);
  ASSERT_EQ(s.tracks.size(), 2u);
  EXPECT_EQ(s.tracks[0].steps.size(), 2u);  // the trailing miss is dropped
  EXPECT_EQ(s.tracks[1].name, p + ":1#2");
  EXPECT_DOUBLE_EQ(s.tracks[1].steps[0].t, 5);
}

TEST(EthReader, ReadsBiwiEthByPedestrian) {
  EXPECT_EQ(sniff_track_format(kEth), TrackFormat::Eth);
  const TrackSet s = read_tracks({kEth});
  EXPECT_EQ(s.tracks.size(), 360u);  // distinct ids in the file
  EXPECT_EQ(s.detections(), 8908);   // one per row
  // Pedestrian 1's first rows: frames 780, 786 at 6 frames per 0.4 s.
  const Track& p1 = s.tracks[0];
  EXPECT_EQ(p1.name, kEth + ":1");
  EXPECT_NEAR(p1.steps[0].t, 780 * 0.4 / 6, 1e-9);
  EXPECT_NEAR(p1.steps[1].t - p1.steps[0].t, 0.4, 1e-9);
  EXPECT_EQ(p1.steps[0].z, Eigen::Vector2d(8.457, 3.588));
  EXPECT_EQ(p1.steps[0].line, 1);
  for (const Track& t : s.tracks)
    for (size_t i = 1; i < t.steps.size(); ++i) {
      const double dt = t.steps[i].t - t.steps[i - 1].t;
      ASSERT_NEAR(dt / 0.4, std::round(dt / 0.4), 1e-6) << t.name;
    }
}

TEST(EthReader, UcyStepsTenFramesAndSkippedFramesAreMisses) {
  const TrackSet s = read_tracks({kUcy});
  EXPECT_EQ(s.tracks.size(), 415u);
  for (const Track& t : s.tracks)
    for (size_t i = 1; i < t.steps.size(); ++i)
      ASSERT_NEAR(t.steps[i].t - t.steps[i - 1].t, 0.4, 1e-6) << t.name;

  const std::string p = write_temp("skip.txt", "0 1 1.0 2.0\n10 1 1.5 2.1\n30 1 2.5 2.3\n");
  const TrackSet k = read_tracks({p});
  ASSERT_EQ(k.tracks[0].steps.size(), 4u);
  EXPECT_FALSE(k.tracks[0].steps[2].present);
  EXPECT_NEAR(k.tracks[0].steps[2].t, 0.8, 1e-12);
}

TEST(EthReader, HugeFrameGapIsAGapNotBillionsOfMisses) {
  // Found by the fuzzer (tests/fuzz/regressions/eth_trajectories/): a frame number 1e13 after
  // the previous one filled 1e12 missed detections, hanging until memory ran out.
  const std::string p =
      write_temp("gap.txt", "0 1 1.0 2.0\n6 1 1.5 2.1\n12 1 2.0 2.2\n7807806678066 1 2.5 2.3\n");
  const TrackSet k = read_tracks({p});
  ASSERT_EQ(k.tracks.size(), 1u);
  EXPECT_EQ(k.tracks[0].steps.size(), 4u);
  EXPECT_EQ(k.tracks[0].detections(), 4);
  // Up to kMaxEthFilledMisses in a row are still misses.
  const std::string q = write_temp("long_gap.txt", "0 1 1 2\n6 1 1 2\n" +
                                                       std::to_string(6 * (kMaxEthFilledMisses + 2)) +
                                                       " 1 1 2\n");
  EXPECT_EQ(read_tracks({q}).tracks[0].steps.size(), static_cast<size_t>(kMaxEthFilledMisses + 3));
}

TEST(BadInput, AWideHeaderOverManyBlankLinesIsNotAQuadraticAllocation) {
  // Seen while writing the CSV fuzz target (tests/fuzz/regressions/track_csv/): the table
  // reserved lines x header cells up front, 80 GB for this 200 kB file: std::bad_alloc.
  const std::string p = write_temp("wide.csv", "track,t,x,y" + std::string(100000, ',') + "\n" +
                                                   std::string(100000, '\n'));
  const std::string e = read_error(p);
  EXPECT_NE(e.find(p + ": no data rows after the header"), std::string::npos) << e;
}

TEST(BadInput, EmptyFile) {
  const std::string p = write_temp("empty.csv", "");
  const std::string e = read_error(p);
  EXPECT_NE(e.find(p + ": empty file"), std::string::npos) << e;
}

TEST(BadInput, WrongColumns) {
  const std::string p = write_temp("cols.csv", "id,time,x,y\n1,0,1,2\n");
  const std::string e = read_error(p);
  EXPECT_NE(e.find(p + ":1: missing column 'track'"), std::string::npos) << e;
  EXPECT_NE(e.find("track,t,x,y"), std::string::npos) << e;
}

TEST(BadInput, NonNumericValues) {
  const std::string p = write_temp("nan.csv", "track,t,x,y\n1,0,1,2\n1,0.1,abc,2\n");
  EXPECT_NE(read_error(p).find(p + ":3: column 'x': 'abc' is not a finite number"),
            std::string::npos) << read_error(p);
  const std::string q = write_temp("nan.txt", "0 1 1.0 2.0\n6 1 1.5 oops\n");
  EXPECT_NE(read_error(q).find(q + ":2: column 4 (y): 'oops'"), std::string::npos) << read_error(q);
  const std::string r = write_temp("inf.csv", "track,t,x,y\n1,inf,1,2\n");
  EXPECT_NE(read_error(r).find(r + ":2: column 't'"), std::string::npos) << read_error(r);
}

TEST(BadInput, RaggedRowsAndHalfMisses) {
  const std::string p = write_temp("ragged.csv", "track,t,x,y\n1,0,1,2\n1,0.1,1\n");
  EXPECT_NE(read_error(p).find(p + ":3: row has 3 cells"), std::string::npos) << read_error(p);
  const std::string q = write_temp("half.csv", "track,t,x,y\n1,0,1,\n");
  EXPECT_NE(read_error(q).find(q + ":2: only one of x and y is empty"), std::string::npos);
  const std::string r = write_temp("dup.csv", "track,t,x,y\n1,0,1,2\n1,0,1,2\n");
  try {
    normalise_tracks(read_tracks({r}), 2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(r + ":3: track '" + r + ":1' has two rows at t = 0"),
              std::string::npos) << e.what();
  }
}

TEST(BadInput, MissingFile) {
  EXPECT_NE(read_error("/nonexistent/x.csv").find("/nonexistent/x.csv: cannot open"),
            std::string::npos);
}
