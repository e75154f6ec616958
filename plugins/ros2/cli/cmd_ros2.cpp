// `tether ros2 list` (the topics and types seen on a ROS domain, like `ros2 topic list -t`),
// `tether ros2 echo TOPIC` (its messages as JSON lines), and the `tether run` hook that names
// a graph's ROS node after its file.
#include <spdlog/spdlog.h>
#include <tether/cli.hpp>
#include <tether/message_registry.hpp>
#include <tether/runtime.hpp>

#include <atomic>
#include <chrono>
#include <cstring>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#if __has_include(<tether/framework_messages.hpp>)
#include <tether/framework_messages.hpp>
#define TETHER_ROS2_HAVE_FRAMEWORK_MESSAGES 1
#endif

#include "dds_domain.hpp"

namespace tether::ros2 {
namespace {

struct TopicInfo {
  std::set<std::string> types;
  int writers = 0, readers = 0;
};

// Topics and types from the DDS built-in topics, after `wait_s` of discovery.
std::map<std::string, TopicInfo> discover(const std::shared_ptr<Domain>& d, double wait_s) {
  std::map<std::string, TopicInfo> topics;
  const dds_entity_t pub = dds_create_reader(d->participant(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const dds_entity_t sub = dds_create_reader(d->participant(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
  dds_guid_t own;
  dds_get_guid(d->participant(), &own);
  for (dds_entity_t r : {pub, sub}) {
    constexpr int N = 64;
    void* samples[N] = {nullptr};
    dds_sample_info_t infos[N];
    for (;;) {
      // take, not read: read hands the same samples back again and again, so a domain with
      // N or more endpoints would never end the loop. These readers are ours alone.
      const dds_return_t n = dds_take(r, samples, infos, N, N);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i) {
        const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        if (!infos[i].valid_data || infos[i].instance_state != DDS_IST_ALIVE) continue;
        if (std::memcmp(e->participant_key.v, own.v, 16) == 0) continue;  // our own discovery endpoints
        TopicInfo& t = topics[e->topic_name];
        t.types.insert(e->type_name);
        (r == pub ? t.writers : t.readers)++;
      }
      dds_return_loan(r, samples, n);
    }
  }
  dds_delete(pub);
  dds_delete(sub);
  return topics;
}

std::atomic<bool> echo_stop{false};

TETHER_CLI_COMMAND([](CLI::App& app) {
  CLI::App* ros2 = nullptr;
  try {
    ros2 = app.get_subcommand("ros2");
  } catch (const CLI::OptionNotFound&) {
    ros2 = app.add_subcommand("ros2", "ROS 2 over Cyclone DDS: topics on a domain (docs/ros2.md)");
    ros2->require_subcommand(1);
  }
  auto* list = ros2->add_subcommand("list", "topics and their types seen on the domain, like "
                                            "`ros2 topic list -t`");
  auto domain = std::make_shared<int>(-1);
  auto wait_s = std::make_shared<double>(2.0);
  auto all = std::make_shared<bool>(false);
  auto counts = std::make_shared<bool>(false);
  list->add_option("--domain", *domain, "ROS domain id (default $ROS_DOMAIN_ID, else 0)");
  list->add_option("--wait", *wait_s, "seconds of discovery before printing")->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  list->add_flag("--all", *all, "also DDS topics that are not ROS topics (their DDS names)");
  list->add_flag("--count", *counts, "print how many writers and readers each topic has");
  auto nodes = std::make_shared<bool>(false);
  list->add_flag("--nodes", *nodes, "list the ROS nodes instead (from ros_discovery_info), like "
                                    "`ros2 node list`");
  list->callback([=] {
    std::map<std::string, TopicInfo> topics;
    try {
      auto d = Domain::get(resolve_domain(*domain));
      topics = discover(d, *wait_s);
      if (*nodes) {
        for (const auto& n : d->remote_ros_nodes())
          std::cout << n << "\n";
        return;
      }
    } catch (const std::exception& e) {
      spdlog::error("tether ros2 list: {}", e.what());
      cli::fail(1);
    }
    for (const auto& [dds_name, t] : topics) {
      std::string name = ros_topic_name(dds_name);
      if (name.empty()) {
        if (!*all) continue;
        name = dds_name;
      }
      std::string types;
      for (const auto& ty : t.types) types += (types.empty() ? "" : ", ") + ros_type_name(ty);
      std::cout << name << " [" << types << "]";
      if (*counts) std::cout << " " << t.writers << " writer(s), " << t.readers << " reader(s)";
      std::cout << "\n";
    }
  });

  auto* echo = ros2->add_subcommand("echo", "print a topic's messages as JSON lines");
  auto topic = std::make_shared<std::string>();
  auto type = std::make_shared<std::string>();
  auto qos = std::make_shared<std::string>("default");
  auto count = std::make_shared<int>(0);
  auto edomain = std::make_shared<int>(-1);
  echo->add_option("topic", *topic, "ROS topic, e.g. /cmd_vel")->required();
  echo->add_option("--type", *type, "ROS type (default: the type its writers publish)");
  echo->add_option("--qos", *qos, "default|sensor_data|reliable|best_effort")->capture_default_str();
  echo->add_option("--count", *count, "stop after this many messages (0: until Ctrl-C)");
  echo->add_option("--domain", *edomain, "ROS domain id (default $ROS_DOMAIN_ID, else 0)");
  echo->callback([=] {
#ifdef TETHER_ROS2_HAVE_FRAMEWORK_MESSAGES
    register_framework_messages();
#endif
    const std::string err = check_topic_name(*topic);
    if (!err.empty()) {
      spdlog::error("tether ros2 echo: topic '{}' {}", *topic, err);
      cli::fail(2);
    }
    const std::string name = (*topic)[0] == '/' ? *topic : "/" + *topic;
    const int dom = resolve_domain(*edomain);
    auto d = Domain::get(dom);
    std::string ros_type = *type;
    if (ros_type.empty()) {
      for (const auto& [dds_name, t] : discover(d, 2.0))
        if (dds_name == dds_topic_name(name) && !t.types.empty()) ros_type = ros_type_name(*t.types.begin());
      if (ros_type.empty()) {
        spdlog::error("tether ros2 echo: nothing publishes {} on domain {} (give --type to wait "
                      "for it)", name, dom);
        cli::fail(1);
      }
    }
    const MessageType* mt = nullptr;
    const Ros2Codec* form = nullptr;
    for (const auto& [m, f] : MessageRegistry::global().find_ros2(ros_type))
      if (f->decode && m->json) {
        mt = m;
        form = f;
        break;
      }
    if (!form) {
      spdlog::error("tether ros2 echo: no tether type reads {} (and writes JSON)", ros_type);
      cli::fail(2);
    }
    Qos q;
    try {
      q = qos_profile(*qos, 0);
    } catch (const std::exception& e) {
      spdlog::error("tether ros2 echo: {}", e.what());
      cli::fail(2);
    }
    auto reader = d->create_reader(name, ros_type, q, Owner{"ros2 echo", default_ros_node_name()});
    std::signal(SIGINT, [](int) { echo_stop = true; });
    int printed = 0, dropped = 0;
    std::vector<Sample> samples;
    while (!echo_stop && (*count == 0 || printed < *count)) {
      samples.clear();
      reader->take(samples, 100'000'000);
      for (const auto& s : samples) {
        try {
          Ros2Header h;
          Packet p = form->decode(s.bytes, &h);
          // As ros2_subscriber stamps it: a form without a header gets the source timestamp.
          p = p.restamped(message_stamp(s, h.has_stamp, h.stamp_ns), p.seq);
          std::cout << mt->json->encode(p, {}) << "\n" << std::flush;
          if (*count && ++printed >= *count) break;
        } catch (const std::exception& e) {
          if (dropped++ == 0) spdlog::warn("{}: dropped a sample of {} bytes: {}", name, s.bytes.size(), e.what());
        }
      }
    }
  });
});

// `tether run G`: the graph's ROS node is tether_<file stem> unless a node names its own.
const cli::RunExtensionRegistrar run_hook(cli::RunExtension{
    [](CLI::App&) {},
    [](Runtime&, const RunOptions&, const std::string& graph_file) -> std::shared_ptr<void> {
      if (!graph_file.empty())
        set_default_ros_node_name("tether_" + std::filesystem::path(graph_file).stem().string());
      return nullptr;
    }});

}  // namespace
}  // namespace tether::ros2
