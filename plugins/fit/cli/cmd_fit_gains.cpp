// `tether fit gains LOG... --out FILE`: identify each logged actuator, then tune the gains of
// its controller (pan_tilt_pd, base_rotation, face_area_speed) on the identified plant.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tether/cli.hpp"
#include "control_laws.hpp"
#include "fit_commands.hpp"
#include "gain_tuning.hpp"
#include "gains_report.hpp"
#include "plugin_defaults.hpp"
#include "track_data.hpp"

namespace tether::fit {
namespace {

struct GainsArgs {
  std::vector<std::string> logs;
  std::string out, channel, plots, command, response;
  double max_delay = 1.0, max_overshoot = 0.1, max_saturated = 0.3, ref_distance = 1.5;
};

// The controller's defaults and limits, as its plugin declares them.
struct ControllerDefaults {
  Gains gains;
  LoopSpec loop;
};

ControllerDefaults controller_defaults(Channel c) {
  ControllerDefaults d;
  d.loop.channel = c;
  auto num = plugin_default_double;
  switch (c) {
    case Channel::Pan:
    case Channel::Tilt: {
      const std::string ax = c == Channel::Pan ? "pan" : "tilt";
      d.gains = {num("pan_tilt_pd", "kp_" + ax), num("pan_tilt_pd", "kd_" + ax)};
      d.loop.max_command = num("pan_tilt_pd", "max_" + ax + "_rate");
      d.loop.min_command = -d.loop.max_command;
      d.loop.max_accel = num("pan_tilt_pd", "max_" + ax + "_accel");
      d.loop.step = c == Channel::Pan ? 0.3 : 0.2;  // rad: a face a third of the view off
      break;
    }
    case Channel::Rotation:
      d.gains = {num("base_rotation", "kp"), num("base_rotation", "ki")};
      d.loop.max_command = num("base_rotation", "max_angular");
      d.loop.min_command = -d.loop.max_command;
      d.loop.max_accel = num("base_rotation", "max_angular_accel");
      d.loop.step = 0.5;  // rad between camera and base axes
      break;
    case Channel::Speed:
      d.gains = {num("face_area_speed", "kp"), num("face_area_speed", "ki")};
      d.loop.max_command = num("face_area_speed", "max_linear");
      d.loop.min_command = -num("face_area_speed", "max_reverse");
      d.loop.max_accel = num("face_area_speed", "max_linear_accel");
      d.loop.step = 0.3;  // the person 30% further than the distance held
      break;
  }
  return d;
}

void run(const GainsArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return fmt::format("[{:.3f} s] ", std::chrono::duration<double>(
                                          std::chrono::steady_clock::now() - t0).count());
  };
  const std::string prefix = !a.plots.empty() ? a.plots
                                              : (std::filesystem::path(a.out).parent_path() /
                                                 std::filesystem::path(a.out).stem())
                                                    .string();
  nlohmann::ordered_json channels = nlohmann::ordered_json::array();
  std::string text;
  std::vector<std::string> notes;  // truncated or damaged logs, skipped axes
  std::vector<std::string> all_notes;
  auto print_notes = [&] {
    for (const std::string& n : notes) std::cerr << "note: " << n << "\n";
    all_notes.insert(all_notes.end(), notes.begin(), notes.end());
    notes.clear();
  };
  try {
    load_plugin_module("tether_control");
    ResponseLogOptions options;
    options.channel = a.channel;
    options.command = a.command;
    options.response = a.response;
    const std::vector<ResponseLog> logs = read_response_logs(a.logs, options, &notes);
    print_notes();
    control::GainsFile file;
    // Every section is written, so each controller can read the file; unlogged ones keep
    // their defaults.
    for (Channel c : {Channel::Pan, Channel::Tilt, Channel::Rotation, Channel::Speed}) {
      const Gains g = controller_defaults(c).gains;
      if (is_pd(c)) (c == Channel::Pan ? file.pan : file.tilt) = {g.kp, g.k2, true};
      else (c == Channel::Rotation ? file.rotation : file.speed) = {g.kp, g.k2, true};
    }
    for (const ResponseLog& log : logs) {
      const std::string name = channel_name(log.channel);
      std::cerr << elapsed() << name << ": identifying a "
                << plant_kind_name(plant_kind_for(log.channel)) << " plant from "
                << std::count_if(log.y.begin(), log.y.end(),
                                 [](double y) { return !std::isnan(y); })
                << " samples of " << log.file
                << (log.source.empty() ? "" : " (" + log.source + ")") << "\n";
      const PlantFit pf = identify_plant(log, plant_kind_for(log.channel), a.max_delay);
      ControllerDefaults d = controller_defaults(log.channel);
      d.loop.period_s = log.period_s;
      d.loop.max_overshoot = a.max_overshoot;
      d.loop.max_saturated = a.max_saturated;
      d.loop.ref_distance_m = a.ref_distance;
      d.loop.horizon_s = std::clamp(3 + 20 * (pf.plant.tau + pf.plant.delay), 4.0, 30.0);
      std::cerr << elapsed() << name << ": tuning " << (is_pd(log.channel) ? "PD" : "PI")
                << " gains on the identified plant\n";
      const StepResponse before = simulate_step(pf.plant, d.loop, d.gains);
      const GainTuning tuned = tune_gains(pf.plant, d.loop);
      const Gains g = tuned.gains;
      if (is_pd(log.channel)) (log.channel == Channel::Pan ? file.pan : file.tilt) = {g.kp, g.k2, true};
      else (log.channel == Channel::Rotation ? file.rotation : file.speed) = {g.kp, g.k2, true};

      const char* k2 = is_pd(log.channel) ? "kd" : "ki";
      text += fmt::format(
          "{}: {} K = {:.4g} +- {:.2g}, tau = {:.4g} +- {:.2g} s, delay = {:.4g} +- {:.2g} s "
          "(R2 {:.4f}, rms residual {:.3g})\n",
          name, plant_kind_name(pf.plant.kind), pf.plant.K, pf.K_stderr, pf.plant.tau,
          pf.tau_stderr, pf.plant.delay, pf.delay_stderr, pf.r_squared, pf.rms_residual);
      text += fmt::format(
          "  step {:.3g}: defaults kp={:.4g} {}={:.4g} cost {:.4g} (ITAE {:.4g}, overshoot {:.1f}%, "
          "saturated {:.0f}%)\n  fitted   kp={:.4g} {}={:.4g} cost {:.4g} (ITAE {:.4g}, overshoot "
          "{:.1f}%, saturated {:.0f}%), {} simulations\n",
          d.loop.step, d.gains.kp, k2, d.gains.k2, before.cost, before.itae, 100 * before.overshoot,
          100 * before.saturated, g.kp, k2, g.k2, tuned.step.cost, tuned.step.itae,
          100 * tuned.step.overshoot, 100 * tuned.step.saturated, tuned.evaluations);
      for (const std::string& p : save_gain_plots(log, pf, before, tuned.step, prefix))
        text += "  plot: " + p + "\n";

      nlohmann::ordered_json j;
      j["channel"] = name;
      j["plant"] = plant_kind_name(pf.plant.kind);
      j["K"] = pf.plant.K;
      j["tau"] = pf.plant.tau;
      j["delay"] = pf.plant.delay;
      j["K_stderr"] = pf.K_stderr;
      j["tau_stderr"] = pf.tau_stderr;
      j["delay_stderr"] = pf.delay_stderr;
      j["r_squared"] = pf.r_squared;
      j["gains_before"] = {{"kp", d.gains.kp}, {k2, d.gains.k2}};
      j["gains"] = {{"kp", g.kp}, {k2, g.k2}};
      j["cost_before"] = before.cost;
      j["cost_after"] = tuned.step.cost;
      channels.push_back(j);
    }
    file.save_yaml(a.out);
    text += "wrote " + a.out + "\n";
  } catch (const InputError& e) {
    print_notes();
    std::cerr << "error: " << e.what() << "\n";
    cli::fail(2);
  } catch (const std::exception& e) {
    print_notes();
    std::cerr << "error: " << e.what() << "\n";
    cli::fail(2);
  }
  nlohmann::ordered_json summary;
  summary["channels"] = channels;
  summary["out"] = a.out;
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!all_notes.empty()) summary["notes"] = all_notes;
  std::cout << text << summary.dump() << std::endl;
}

}  // namespace

void add_fit_gains(CLI::App& fit) {
  auto a = std::make_shared<GainsArgs>();
  auto* c = fit.add_subcommand("gains", "identify actuator plants from command/response logs "
                                        "and tune the controllers' gains on them");
  c->add_option("LOG", a->logs, "CSV 'channel,t,command,response' (channel: pan, tilt, "
                                "rotation, speed; or 't,command,response' with --channel), or "
                                "MCAP logs (rotation and speed from the VelocityCommand and "
                                "OdometryPose channels, or the streams of --command/--response)")
      ->required()->check(CLI::ExistingFile);
  c->add_option("--out", a->out, "gains YAML to write (the controllers' gains_file)")->required();
  c->add_option("--channel", a->channel,
                "channel of CSV logs without a 'channel' column, of --command/--response, or "
                "the only one taken from MCAP logs (pan, tilt, rotation, speed)");
  c->add_option("--command", a->command,
                "MCAP: the command stream, TOPIC[:FIELD] (FIELD: dotted path into the JSON "
                "message, e.g. head.command:pan_rate; default from the channel and the topic's "
                "type); with --response and --channel");
  c->add_option("--response", a->response,
                "MCAP: the measured response, TOPIC[:FIELD] (e.g. "
                "odom.pose:angular_velocity.z); with --command and --channel");
  c->add_option("--plots", a->plots, "prefix of the PNG plots (default: --out without extension)");
  c->add_option("--max-delay", a->max_delay, "largest dead time searched, s")->capture_default_str();
  c->add_option("--max-overshoot", a->max_overshoot, "overshoot allowed, share of the step")
      ->capture_default_str();
  c->add_option("--max-saturated", a->max_saturated,
                "share of the step's time the command may be at a limit")->capture_default_str();
  c->add_option("--ref-distance", a->ref_distance, "speed loop: distance held to the person, m")
      ->capture_default_str();
  c->callback([a] { run(*a); });
}

}  // namespace tether::fit
