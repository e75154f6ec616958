// graphs/ros2 on loopback DDS (CYCLONEDDS_URI from CTest): both graphs pass `tether check`;
// camera_to_ros.yaml, fed the sample video, publishes /camera/image_raw and
// /camera/camera_info, which this process reads with a participant of its own and decodes as
// a ROS node would (the frames equal the video's, bit for bit; image and info share stamps);
// follow_ros_robot.yaml, run beside it as a third process, turns those images into /cmd_vel.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <opencv2/videoio.hpp>
#include <set>
#include <thread>

#include "dds_domain.hpp"
#include "scratch.hpp"
#include "shell.hpp"
#include "tether/framework_messages.hpp"
#include "tether/message_registry.hpp"
#include "tether/types.hpp"

namespace {

using namespace tether;
using namespace tether::ros2;

const std::string kTether = std::string(TETHER_BINARY_DIR) + "/bin/tether";
const std::string kVideo = std::string(TETHER_SHARED_DATA) + "/video/vtest.avi";

int domain() { return 140 + static_cast<int>(::getpid() % 50); }

/// `tether ARGS` in the background (output to LOG), its pid.
pid_t start(const std::string& args, const std::string& log) {
  const std::string cmd = "exec " + kTether + " " + args + " > " + log + " 2>&1";
  pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The tether type `tether_type`'s decoder of `ros_type`.
const Ros2Codec* decoder(const std::string& ros_type, const std::string& tether_type) {
  for (const auto& [mt, form] : MessageRegistry::global().find_ros2(ros_type))
    if (mt->name == tether_type && form->decode) return form;
  return nullptr;
}

TEST(Ros2Graphs, PassCheck) {
  for (const char* g : {"graphs/ros2/camera_to_ros.yaml", "graphs/ros2/follow_ros_robot.yaml"}) {
    const auto r = tether_test::sh(kTether + " check " + g);
    EXPECT_EQ(r.status, 0) << g << ":\n" << r.out;
    EXPECT_NE(r.out.find(std::string(g) + ": ok"), std::string::npos) << r.out;
  }
}

TEST(Ros2Graphs, CameraToRosPublishesTheVideoAndFollowRosRobotDrivesCmdVel) {
  register_framework_messages();
  // Loopback only, for this process's participant and the ones it starts.
  ::setenv("CYCLONEDDS_URI",
           "file://" TETHER_SOURCE_DIR "/tests/ros2/dds/cyclonedds_loopback.xml", 1);
  const std::string dom = std::to_string(domain());
  ::setenv("ROS_DOMAIN_ID", dom.c_str(), 1);
  auto d = Domain::get(domain());
  const Owner me{"test", "ros2_graphs_test"};
  auto images = d->create_reader("/camera/image_raw", "sensor_msgs/msg/Image",
                                 qos_profile("sensor_data", 0), me);
  auto infos = d->create_reader("/camera/camera_info", "sensor_msgs/msg/CameraInfo",
                                qos_profile("sensor_data", 0), me);
  auto cmds = d->create_reader("/cmd_vel", "geometry_msgs/msg/Twist", qos_profile("default", 0),
                               me);
  const Ros2Codec* image_form = decoder("sensor_msgs/msg/Image", "Image");
  const Ros2Codec* info_form = decoder("sensor_msgs/msg/CameraInfo", "CameraInfo");
  const Ros2Codec* twist_form = decoder("geometry_msgs/msg/Twist", "VelocityCommand");
  ASSERT_TRUE(image_form && info_form && twist_form);

  const std::string dir = tether_test::scratch_path("ros2_graphs");
  std::system(("mkdir -p " + dir).c_str());
  // The person in the sample video's first frame (graphs/colour_follow.yaml's dry run).
  const pid_t follow =
      start("run graphs/ros2/follow_ros_robot.yaml --set 'det.init_box=[253,220,30,88]'",
            dir + "/follow.log");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // its reader is up
  const pid_t camera = start("run graphs/ros2/camera_to_ros.yaml --set cam.device=-1 --set cam.path=" +
                                 kVideo + " --set cam.width=0 --set cam.height=0 " +
                                 "--set cam.fps=20 --set cam.max_frames=80",
                             dir + "/camera.log");

  std::vector<Sample> got_images, got_infos, got_cmds;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(40);
  while (std::chrono::steady_clock::now() < until &&
         (got_images.size() < 10 || got_infos.size() < 10 || got_cmds.size() < 5)) {
    images->take(got_images, 20'000'000);
    infos->take(got_infos, 1'000'000);
    cmds->take(got_cmds, 1'000'000);
  }
  EXPECT_EQ(wait_exit(camera, 30), 0) << tether_test::slurp(dir + "/camera.log");
  ::kill(follow, SIGTERM);
  const int follow_rc = wait_exit(follow, 10);
  EXPECT_TRUE(follow_rc == 0 || follow_rc == 143) << tether_test::slurp(dir + "/follow.log");

  // The frames as the video has them, to compare the received ones with.
  cv::VideoCapture cap(kVideo);
  ASSERT_TRUE(cap.isOpened());
  std::vector<cv::Mat> frames;
  for (cv::Mat f; frames.size() < 80 && cap.read(f);) frames.push_back(f.clone());

  ASSERT_GE(got_images.size(), 10u) << tether_test::slurp(dir + "/camera.log");
  std::set<int64_t> image_stamps;
  size_t matched = 0;
  for (const Sample& s : got_images) {
    Ros2Header h;
    const Packet p = image_form->decode(s.bytes, &h);
    auto img = p.as<Image>();
    ASSERT_TRUE(img);
    EXPECT_EQ(h.frame_id, "camera");
    EXPECT_EQ(img->encoding, "bgr8");
    EXPECT_EQ(img->pixels.cols, 768);
    EXPECT_EQ(img->pixels.rows, 576);
    EXPECT_GT(h.stamp_ns, 0);
    EXPECT_TRUE(image_stamps.insert(h.stamp_ns).second) << "stamps repeat";
    for (const auto& f : frames)
      if (f.size() == img->pixels.size() && cv::norm(f, img->pixels, cv::NORM_INF) == 0) {
        ++matched;
        break;
      }
  }
  EXPECT_EQ(matched, got_images.size()) << "received frames that are not the video's";

  ASSERT_GE(got_infos.size(), 10u);
  size_t shared = 0;
  for (const Sample& s : got_infos) {
    Ros2Header h;
    auto info = info_form->decode(s.bytes, &h).as<CameraInfo>();
    ASSERT_TRUE(info);
    EXPECT_EQ(info->width, 768);
    EXPECT_EQ(info->height, 576);
    EXPECT_EQ(h.frame_id, "camera");
    shared += image_stamps.count(h.stamp_ns);
  }
  // Each info describes a frame that was sent: the same capture stamp.
  EXPECT_GT(shared, 0u);

  ASSERT_GE(got_cmds.size(), 5u) << tether_test::slurp(dir + "/follow.log");
  for (const Sample& s : got_cmds) {
    Ros2Header h;
    auto v = twist_form->decode(s.bytes, &h).as<VelocityCommand>();
    ASSERT_TRUE(v);
    EXPECT_TRUE(std::isfinite(v->linear) && std::isfinite(v->angular));
  }
}

}  // namespace
