// `tether fit simulate`: detections from the constant-velocity model with known noise.
#include <iostream>
#include <nlohmann/json.hpp>

#include "tether/cli.hpp"
#include "cv_simulator.hpp"
#include "plant_identification.hpp"
#include "plant_simulator.hpp"
#include "fit_commands.hpp"

namespace tether::fit {

void add_fit_simulate(CLI::App& fit) {
  struct Args {
    std::vector<double> q{2000, 1000}, r{9, 4};
    double rxy = 0;
    CvSimulation sim;
    PlantSimulation plant;
    std::string out, channel;
  };
  auto a = std::make_shared<Args>();
  auto* c = fit.add_subcommand("simulate", "write simulated detections (CSV track,t,x,y) from "
                                           "the constant-velocity model with known q and R");
  c->add_option("--q", a->q, "spectral density per axis qx,qy, (units/s^2)^2*s")
      ->delimiter(',')->expected(2)->capture_default_str();
  c->add_option("--r", a->r, "measurement variance per axis rx,ry, units^2")
      ->delimiter(',')->expected(2)->capture_default_str();
  c->add_option("--rxy", a->rxy, "measurement covariance of x and y")->capture_default_str();
  c->add_option("--samples", a->sim.samples, "time steps in all tracks")->capture_default_str();
  c->add_option("--tracks", a->sim.tracks, "number of tracks")->capture_default_str();
  c->add_option("--period", a->sim.period_s, "mean time step, s")->capture_default_str();
  c->add_option("--jitter", a->sim.jitter, "time step varies by +- this fraction")
      ->capture_default_str();
  c->add_option("--miss", a->sim.miss, "probability of a missed detection")->capture_default_str();
  c->add_option("--seed", a->sim.seed, "random seed")->capture_default_str();
  c->add_option("--channel", a->channel, "write a command/response log of this actuator "
                                         "(pan, tilt, rotation, speed) instead of tracks");
  c->add_option("--K", a->plant.plant.K, "plant gain")->capture_default_str();
  c->add_option("--tau", a->plant.plant.tau, "plant time constant, s")->capture_default_str();
  c->add_option("--delay", a->plant.plant.delay, "plant dead time, s")->capture_default_str();
  c->add_option("--duration", a->plant.duration_s, "log length, s")->capture_default_str();
  c->add_option("--amplitude", a->plant.amplitude, "command amplitude")->capture_default_str();
  c->add_option("--noise", a->plant.noise_std, "response noise std")->capture_default_str();
  c->add_option("--out", a->out, "CSV file to write")->required();
  c->callback([a] {
    try {
      if (!a->channel.empty()) {
        a->plant.channel = channel_from_name(a->channel);
        a->plant.plant.kind = plant_kind_for(a->plant.channel);
        a->plant.period_s = a->sim.period_s;
        a->plant.seed = a->sim.seed;
        const ResponseLog log = simulate_response_log(a->plant);
        write_response_log(log, a->out);
        nlohmann::ordered_json j;
        j["out"] = a->out;
        j["channel"] = a->channel;
        j["plant"] = plant_kind_name(a->plant.plant.kind);
        j["samples"] = log.t.size();
        j["K"] = a->plant.plant.K;
        j["tau"] = a->plant.plant.tau;
        j["delay"] = a->plant.plant.delay;
        std::cout << j.dump() << std::endl;
        return;
      }
      a->sim.q = {a->q.at(0), a->q.at(1)};
      a->sim.R << a->r.at(0), a->rxy, a->rxy, a->r.at(1);
      const TrackSet data = simulate_cv(a->sim);
      write_track_csv(data, a->out);
      nlohmann::ordered_json j;
      j["out"] = a->out;
      j["samples"] = data.steps();
      j["detections"] = data.detections();
      j["tracks"] = data.tracks.size();
      j["q"] = a->q;
      j["r"] = a->r;
      j["rxy"] = a->rxy;
      std::cout << j.dump() << std::endl;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      cli::fail(2);
    }
  });
}

}  // namespace tether::fit
