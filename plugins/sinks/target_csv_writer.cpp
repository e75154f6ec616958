// target_csv_writer: one CSV row per Target (detector or filter output), for plots and
// evaluation outside tether; the truth columns come from the optional `truth` input.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cstdio>

#include "output_path.hpp"
#include "row_file.hpp"

namespace tether::sinks {

class TargetCsvWriter : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Writes each Target as a CSV row: frame, stamp, present, centre, area, box, truth.");
    in_ = s.input<Target>("target", "target to record");
    truth_ = s.input<GroundTruth>("truth", "ground truth: the truth columns of the row whose "
                                           "stamp it has (else 0)")
                 .latest()
                 .optional();
    s.param("path", &path_, "", "CSV file").required();
    s.param("buffered", &buffered_, false,
            "false: each row reaches the file as it is written, so a crash or SIGKILL loses "
            "none; true: rows are written in blocks (fewer writes, a crash loses the last "
            "block)");
  }

  void start(const Params&) override {
    check_writable(path_, "target CSV");
    out_.open(path_, "target CSV", buffered_);
    out_.write("frame,stamp_s,present,cx,cy,area,box_x,box_y,box_w,box_h,confidence,"
               "has_truth,truth_x,truth_y,truth_w,truth_h\n");
  }

  void process(Context& ctx) override {
    auto t = ctx.get(in_);
    // The truth of this frame: the newest one, when its stamp is the target's.
    GroundTruth g;
    if (auto truth = ctx.get(truth_); truth && ctx.packet(truth_).stamp_ns == ctx.stamp_ns())
      g = *truth;
    char row[512];
    std::snprintf(row, sizeof row,
                  "%lld,%.6f,%d,%.3f,%.3f,%.1f,%.3f,%.3f,%.3f,%.3f,%.4f,%d,%.3f,%.3f,%.3f,%.3f\n",
                  ++frame_, ctx.stamp_ns() * 1e-9, t->present ? 1 : 0, t->center.x, t->center.y,
                  t->area, t->box.x, t->box.y, t->box.width, t->box.height, t->confidence,
                  g.present ? 1 : 0, g.box.x, g.box.y, g.box.width, g.box.height);
    out_.write(row);
  }

  void stop() override { out_.close(); }

 private:
  Input<Target> in_;
  Input<GroundTruth> truth_;
  std::string path_;
  bool buffered_ = false;
  RowFile out_;
  long long frame_ = 0;
};

}  // namespace tether::sinks

TETHER_PLUGIN(tether::sinks::TargetCsvWriter, "target_csv_writer")
