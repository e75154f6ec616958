// `tether check|run|dot --machine` on the split corridor graph, through build/bin/tether (a few
// seconds each: label slow).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <string>

#include "shell.hpp"

namespace {

// The command line: check's summary, --machine's errors with their place, exit codes.
TEST(DistributedCli, CliCheckRunAndDotTakeMachine) {
  const std::string tether = std::string(TETHER_BINARY_DIR) + "/bin/tether -q ";
  const std::string g = " graphs/distributed/corridor_colour.yaml";
  auto r = tether_test::sh(tether + "check" + g);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("ok (9 nodes, 19 edges; machines: robot (3 nodes) laptop (6 nodes), "
                       "6 DDS topics)"),
            std::string::npos)
      << r.out;
  r = tether_test::sh(tether + "check" + g + " --machine laptop");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("ok (12 nodes, 14 edges on machine laptop)"), std::string::npos) << r.out;
  r = tether_test::sh(tether + "check" + g + " --machine lapto");
  EXPECT_EQ(WEXITSTATUS(r.status), 2) << r.out;
  EXPECT_NE(r.out.find("corridor_colour.yaml:17:12: error: --machine lapto: no node of the "
                       "graph runs on 'lapto'; did you mean 'laptop'?"),
            std::string::npos)
      << r.out;
  r = tether_test::sh(tether + "run" + g + " --machine robot --deterministic");
  EXPECT_EQ(WEXITSTATUS(r.status), 2) << r.out;
  EXPECT_NE(r.out.find("--deterministic with --machine"), std::string::npos) << r.out;
  r = tether_test::sh(tether + "dot" + g + " --machine laptop");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"rx_sim_image\" [label=\"{rx_sim_image\\n(ros2_subscriber)|"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("laptop (this process)"), std::string::npos) << r.out;
}

}  // namespace
