// `tether hw probe visca --device PATH [--goto PAN_DEG,TILT_DEG]`: numbers the VISCA chain,
// optionally moves the head, asks where it is and prints one JSON line. Angles are those of
// visca_ptz's `state` (REP 103: pan > 0 left, tilt > 0 up), in degrees.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <tether/cli.hpp>

#include "tether/hw/probe_command.hpp"
#include "tether/hw/visca_camera.hpp"

namespace {

namespace v = tether::hw::visca;

struct ProbeViscaArgs {
  std::string device, go_to;
  int baud = 9600, address = 1, timeout_ms = 1000;
};

int run_probe(const ProbeViscaArgs& a) {
  double pan_goal = 0, tilt_goal = 0;
  if (!a.go_to.empty()) {
    char rest = 0;
    if (std::sscanf(a.go_to.c_str(), "%lf,%lf%c", &pan_goal, &tilt_goal, &rest) != 2 ||
        !std::isfinite(pan_goal) || !std::isfinite(tilt_goal)) {
      std::cerr << "error: --goto '" << a.go_to << "': expected PAN_DEG,TILT_DEG, e.g. 30,-10\n";
      return 2;
    }
    const double pan_lim = v::kPanMaxCounts / v::kPanCountsPerDeg;
    const double tilt_lim = v::kTiltMaxCounts / v::kTiltCountsPerDeg;
    if (std::abs(pan_goal) > pan_lim || std::abs(tilt_goal) > tilt_lim) {
      std::cerr << "error: --goto " << a.go_to << ": the EVI-D31 pans -" << pan_lim << ".."
                << pan_lim << " deg and tilts -" << tilt_lim << ".." << tilt_lim << " deg\n";
      return 2;
    }
  }
  nlohmann::ordered_json out;
  out["connected"] = false;
  out["device"] = a.device;
  out["protocol"] = "visca";
  try {
    v::ViscaCamera cam(a.device, a.baud, a.address, a.timeout_ms);
    cam.initialize();
    if (!a.go_to.empty()) {
      const int pan = v::pan_counts_from_deg(-pan_goal), tilt = v::tilt_counts_from_deg(tilt_goal);
      // Time to get there from anywhere at full speed, with a margin.
      const double travel_s = 200.0 / (v::kPanSpeedMax * v::kPanDegPerSpeed) +
                              50.0 / (v::kTiltSpeedMax * v::kTiltDegPerSpeed);
      std::cerr << "moving to pan " << pan_goal << " deg, tilt " << tilt_goal << " deg\n";
      cam.command(v::pan_tilt_absolute(a.address, v::kPanSpeedMax, v::kTiltSpeedMax, pan, tilt),
                  "Pan-tiltDrive AbsolutePosition", true,
                  static_cast<int>(travel_s * 2000) + a.timeout_ms);
    }
    const v::PanTiltCounts pt = cam.pan_tilt_position();
    const int zoom = cam.zoom_position();
    out["connected"] = true;
    out["pan_deg"] = -v::pan_deg_from_counts(pt.pan);
    out["tilt_deg"] = v::tilt_deg_from_counts(pt.tilt);
    out["zoom"] = zoom;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    out["reason"] = e.what();
    std::cout << out.dump() << "\n";
    return 1;
  }
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto a = std::make_shared<ProbeViscaArgs>();
  auto* c = tether::hw::hw_probe_command(app)->add_subcommand(
      "visca", "Sony EVI-D31 (VISCA): address set, IF_Clear, pan/tilt and zoom inquiry");
  c->add_option("--device", a->device, "serial port, e.g. /dev/ttyUSB0")->required();
  c->add_option("--goto", a->go_to,
                "move first to PAN_DEG,TILT_DEG (pan > 0 left, tilt > 0 up) and wait for it");
  c->add_option("--baud", a->baud, "line speed")->capture_default_str();
  c->add_option("--address", a->address, "camera on the daisy chain")
      ->capture_default_str()
      ->check(CLI::Range(1, 7));
  c->add_option("--timeout-ms", a->timeout_ms, "longest wait for each reply")
      ->capture_default_str()
      ->check(CLI::Range(10, 60000));
  c->callback([a] {
    if (const int code = run_probe(*a)) tether::cli::fail(code);
  });
});
