// Graphs split across machines (framework/core/graph_machines.cpp), with the real plugins and
// the framework's real ROS 2 forms: where each node runs, what each cross-machine edge becomes
// (topic, ROS type, QoS), the part one machine runs, and how check/dot show them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "graph_png.hpp"
#include "scratch.hpp"
#include "tether/framework_messages.hpp"
#include "tether/graph.hpp"

namespace fs = std::filesystem;
using namespace tether;

namespace {

const std::string kCorridor =
    std::string(TETHER_SOURCE_DIR) + "/graphs/distributed/corridor_colour.yaml";

class Distributed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    PluginRegistry::global().load_default();
    register_framework_messages();
  }
  std::unique_ptr<Graph> build(const std::string& yaml, Diagnostics& d,
                               const std::string& name = "inline.yaml") {
    desc_ = load_graph_string(yaml, name, d);
    return build_graph(desc_, PluginRegistry::global(), d);
  }
  GraphDesc desc_;
};

const GraphNode* node(const Graph& g, const std::string& name) {
  int i = g.find(name);
  return i < 0 ? nullptr : &g.nodes[i];
}

std::string param(const GraphNode& n, const std::string& key) {
  auto it = n.desc.params.find(key);
  return it == n.desc.params.end() ? "<none>" : it->second.text();
}

const GraphEdge* edge(const Graph& g, const std::string& from, const std::string& to) {
  for (const auto& e : g.edges)
    if (e.desc.from_node + "." + e.desc.from_port == from &&
        e.desc.to_node + "." + e.desc.to_port == to)
      return &e;
  return nullptr;
}

TEST_F(Distributed, DefaultMachineCoversItsFileAndTheIncludesThatSetNone) {
  const fs::path dir = tether_test::scratch_dir() / "default_machine";
  fs::create_directories(dir);
  std::ofstream(dir / "robot_part.yaml") << "default_machine: robot\n"
                                            "nodes:\n  cam: {plugin: video_source}\n";
  std::ofstream(dir / "plain.yaml") << "nodes:\n  log: {plugin: command_log}\n";
  std::ofstream(dir / "split-graph.yaml")
      << "default_machine: laptop\ninclude: [robot_part.yaml, plain.yaml]\n"
         "nodes:\n  other: {plugin: command_log, machine: base}\n"
         "edges: [cam.image -> log.command, cam.image -> other.command]\n";
  Diagnostics d;
  GraphDesc g = load_graph_file((dir / "split-graph.yaml").string(), d);
  ASSERT_TRUE(d.ok()) << d.format();
  ASSERT_EQ(g.nodes.size(), 3u);
  EXPECT_EQ(g.nodes[0].machine, "robot");   // the include's own default
  EXPECT_EQ(g.nodes[1].machine, "laptop");  // the including file's
  EXPECT_EQ(g.nodes[2].machine, "base");    // its own
  EXPECT_EQ(g.name, "split_graph");         // the file's stem as a ROS name
}

TEST_F(Distributed, CorridorEdgesBecomeTopicsWithTheirRosTypes) {
  Diagnostics d;
  auto g = load_graph(kCorridor, {}, PluginRegistry::global(), d);
  ASSERT_NE(g, nullptr) << d.format();
  EXPECT_EQ(g->name, "corridor_colour");
  EXPECT_EQ(g->machines, (std::vector<std::string>{"robot", "laptop"}));
  const auto links = machine_links(*g);
  struct Want {
    std::string topic, tether_type, ros_type, from;
    size_t edges;
  };
  const std::vector<Want> want = {
      {"/tether/corridor_colour/sim/image", "Image", "sensor_msgs/msg/Image", "robot", 2},
      {"/tether/corridor_colour/sim/head", "PanTiltCommand", "sensor_msgs/msg/JointState",
       "robot", 1},
      {"/tether/corridor_colour/kf/target", "Target", "vision_msgs/msg/Detection2D", "laptop", 2},
      {"/tether/corridor_colour/kf/window", "Window", "tether_msgs/msg/Window", "laptop", 1},
      {"/tether/corridor_colour/head/command", "PanTiltCommand", "sensor_msgs/msg/JointState",
       "laptop", 1},
      // TwistStamped, not Twist: the form with a header, so the capture stamp crosses.
      {"/tether/corridor_colour/base_cmd/command", "VelocityCommand",
       "geometry_msgs/msg/TwistStamped", "laptop", 1},
  };
  ASSERT_EQ(links.size(), want.size());
  for (const auto& w : want) {
    auto it = std::find_if(links.begin(), links.end(),
                           [&](const MachineLink& l) { return l.topic == w.topic; });
    ASSERT_NE(it, links.end()) << w.topic;
    EXPECT_EQ(it->tether_type, w.tether_type) << w.topic;
    EXPECT_EQ(it->ros_type, w.ros_type) << w.topic;
    EXPECT_EQ(it->from_machine, w.from) << w.topic;
    EXPECT_EQ(it->edges.size(), w.edges) << w.topic;
    EXPECT_EQ(it->qos, "reliable") << w.topic;  // block edges
    EXPECT_EQ(it->depth, 8u) << w.topic;
  }
}

TEST_F(Distributed, EdgePoliciesMapToQos) {
  Diagnostics d;
  auto g = build(R"(
nodes:
  cam: {plugin: video_source, machine: robot, params: {path: none.avi}}
  a: {plugin: command_log, machine: laptop}
  b: {plugin: command_log, machine: base}
  odo: {plugin: video_source, machine: robot, params: {path: none.avi}}
  c: {plugin: command_log, machine: laptop}
edges:
  - {from: cam.image, to: a.command, policy: keep-latest}
  - {from: cam.image, to: b.command, policy: drop-oldest, depth: 3}
  - {from: odo.image, to: c.command, policy: keep-latest}
)", d);
  ASSERT_NE(g, nullptr) << d.format();
  const auto links = machine_links(*g);
  ASSERT_EQ(links.size(), 2u);
  // One topic for both readers of cam.image: the stricter edge decides.
  EXPECT_EQ(links[0].topic, "/tether/inline/cam/image");
  EXPECT_EQ(links[0].to_machines, (std::vector<std::string>{"laptop", "base"}));
  EXPECT_EQ(links[0].qos, "reliable");
  EXPECT_EQ(links[0].depth, 3u);
  EXPECT_EQ(links[0].policy, QueuePolicy::DropOldest);
  // Only the newest matters: best effort, keep-last 1.
  EXPECT_EQ(links[1].qos, "best_effort");
  EXPECT_EQ(links[1].depth, 1u);
  EXPECT_EQ(links[1].policy, QueuePolicy::KeepLatest);
}

TEST_F(Distributed, EachMachineGetsItsNodesAndDdsNodesForTheCrossingEdges) {
  Diagnostics d;
  auto g = build(R"(
nodes:
  cam: {plugin: video_source, machine: robot, params: {path: none.avi}}
  d: {plugin: command_log, machine: robot}
  a: {plugin: command_log, machine: laptop}
  rx_cam_image: {plugin: command_log, machine: laptop}
edges:
  - cam.image -> d.command
  - {from: cam.image, to: a.command, policy: drop-oldest, depth: 3}
  - {from: cam.image, to: rx_cam_image.command, policy: keep-latest}
)", d);
  ASSERT_NE(g, nullptr) << d.format();

  auto laptop = build_machine_graph(desc_, *g, "laptop", PluginRegistry::global(), d);
  ASSERT_NE(laptop, nullptr) << d.format();
  EXPECT_EQ(laptop->machine, "laptop");
  ASSERT_EQ(laptop->nodes.size(), 3u);  // a, the user's rx_cam_image, and the subscriber
  const GraphNode* rx = node(*laptop, "rx_cam_image_2");  // the user's name is kept
  ASSERT_NE(rx, nullptr);
  EXPECT_EQ(rx->desc.plugin, "ros2_subscriber");
  EXPECT_EQ(param(*rx, "topic"), "/tether/inline/cam/image");
  EXPECT_EQ(param(*rx, "type"), "sensor_msgs/msg/Image");
  EXPECT_EQ(param(*rx, "as"), "Image");
  EXPECT_EQ(param(*rx, "qos"), "reliable");
  EXPECT_EQ(param(*rx, "depth"), "3");
  EXPECT_EQ(param(*rx, "end_with_publisher"), "true");
  EXPECT_EQ(param(*rx, "ros_node"), "tether_inline_laptop");
  EXPECT_EQ(rx->output_types[0], "Image");
  // Each local edge keeps its own policy.
  const GraphEdge* to_a = edge(*laptop, "rx_cam_image_2.out", "a.command");
  ASSERT_NE(to_a, nullptr);
  EXPECT_EQ(to_a->desc.policy, QueuePolicy::DropOldest);
  EXPECT_EQ(to_a->desc.depth, 3u);
  const GraphEdge* to_user = edge(*laptop, "rx_cam_image_2.out", "rx_cam_image.command");
  ASSERT_NE(to_user, nullptr);
  EXPECT_EQ(to_user->desc.policy, QueuePolicy::KeepLatest);
  // The subscriber starts before the rest (readers exist before writers wait).
  EXPECT_EQ(laptop->nodes[laptop->topo_order.front()].desc.name, "rx_cam_image_2");

  auto robot = build_machine_graph(desc_, *g, "robot", PluginRegistry::global(), d);
  ASSERT_NE(robot, nullptr) << d.format();
  ASSERT_EQ(robot->nodes.size(), 3u);  // cam, d, the publisher
  const GraphNode* tx = node(*robot, "tx_cam_image");
  ASSERT_NE(tx, nullptr);
  EXPECT_EQ(tx->desc.plugin, "ros2_publisher");
  EXPECT_EQ(param(*tx, "topic"), "/tether/inline/cam/image");
  EXPECT_EQ(param(*tx, "type"), "sensor_msgs/msg/Image");
  EXPECT_NE(param(*tx, "wait_for_subscriber"), "<none>");
  const GraphEdge* in = edge(*robot, "cam.image", "tx_cam_image.in");
  ASSERT_NE(in, nullptr);
  EXPECT_EQ(in->desc.policy, QueuePolicy::DropOldest);
  EXPECT_EQ(in->desc.depth, 3u);
  EXPECT_NE(edge(*robot, "cam.image", "d.command"), nullptr);
  EXPECT_TRUE(d.ok()) << d.format();
}

TEST_F(Distributed, CorridorPartsKeepFeedbackEdgesDelayed) {
  Diagnostics d;
  auto robot = load_graph_for_machine(kCorridor, {}, "robot", PluginRegistry::global(), d);
  ASSERT_NE(robot, nullptr) << d.format();
  std::vector<std::string> names;
  for (const auto& n : robot->nodes) names.push_back(n.desc.name);
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"rx_base_cmd_command", "rx_head_command",
                                              "rx_kf_target", "rx_kf_window", "score", "sim",
                                              "tx_sim_head", "tx_sim_image", "video"}));
  const GraphEdge* cmd = edge(*robot, "rx_base_cmd_command.out", "sim.cmd_vel");
  ASSERT_NE(cmd, nullptr);
  EXPECT_TRUE(cmd->desc.delayed);
  auto laptop = load_graph_for_machine(kCorridor, {}, "laptop", PluginRegistry::global(), d);
  ASSERT_NE(laptop, nullptr) << d.format();
  EXPECT_EQ(laptop->nodes.size(), 12u);  // 6 follower nodes, 2 subscribers, 4 publishers
  EXPECT_NE(edge(*laptop, "rx_sim_image.out", "det.image"), nullptr);
  EXPECT_NE(edge(*laptop, "rx_sim_image.out", "head.image"), nullptr);
  EXPECT_NE(edge(*laptop, "kf.window", "det.window"), nullptr);  // local feedback stays
}

TEST_F(Distributed, UnknownMachineAndUnsplitGraphsAreErrorsWithPlaces) {
  Diagnostics d;
  EXPECT_EQ(load_graph_for_machine(kCorridor, {}, "lapto", PluginRegistry::global(), d), nullptr);
  ASSERT_EQ(d.items().size(), 1u);
  EXPECT_NE(d.items()[0].message.find("no node of the graph runs on 'lapto'; did you mean "
                                      "'laptop'? (its machines: robot, laptop)"),
            std::string::npos)
      << d.format();
  EXPECT_GT(d.items()[0].where.line, 0);

  Diagnostics d2;
  const std::string plain = std::string(TETHER_SOURCE_DIR) + "/graphs/sim/corridor_colour.yaml";
  EXPECT_EQ(load_graph_for_machine(plain, {}, "robot", PluginRegistry::global(), d2), nullptr);
  ASSERT_EQ(d2.items().size(), 1u);
  EXPECT_NE(d2.items()[0].message.find("the graph names no machines"), std::string::npos);
}

TEST_F(Distributed, DotDrawsAClusterPerMachineAndLabelsTheTopics) {
  Diagnostics d;
  auto g = load_graph(kCorridor, {}, PluginRegistry::global(), d);
  ASSERT_NE(g, nullptr) << d.format();
  const std::string dot = g->to_dot();
  EXPECT_NE(dot.find("subgraph \"cluster_robot\""), std::string::npos);
  EXPECT_NE(dot.find("subgraph \"cluster_laptop\""), std::string::npos);
  EXPECT_NE(dot.find("/tether/corridor_colour/sim/image\\nsensor_msgs/msg/Image (reliable)"),
            std::string::npos)
      << dot;
  // sim is drawn inside the robot's cluster, det inside the laptop's.
  const size_t robot = dot.find("cluster_robot"), laptop = dot.find("cluster_laptop");
  const size_t sim = dot.find("\"sim\" [label"), det = dot.find("\"det\" [label");
  EXPECT_TRUE(robot < sim && sim < laptop) << dot;
  EXPECT_GT(det, laptop);

  // The PNG: a band per machine, the robot's above the laptop's.
  const auto pic = cli::draw_graph(*g, 1.0);
  int robot_bottom = 0, laptop_top = 1 << 30;
  for (const auto& b : pic.boxes) {
    const std::string& m = g->nodes[g->find(b.node)].desc.machine;
    if (m == "robot") robot_bottom = std::max(robot_bottom, b.rect.y + b.rect.height);
    else laptop_top = std::min(laptop_top, b.rect.y);
  }
  EXPECT_LT(robot_bottom, laptop_top);
}

}  // namespace
