// `vigor op` as a process against a stand-in gateway (this test): store-position reads the
// robot's joint state into the positions file, move-to NAME sends exactly those angles, and a
// bad target is refused without sending anything.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>

#include "vigor/operator_tool/stored_positions.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor {
namespace {

using namespace std::chrono_literals;

runtime::ExitStatus run_op(const std::vector<std::string>& args, std::string* output) {
  std::vector<std::string> argv = {test::bin("vigor_op"), "--domain",
                                   std::to_string(test::domain_id())};
  argv.insert(argv.end(), args.begin(), args.end());
  auto mutex = std::make_shared<std::mutex>();
  runtime::ChildProcess p({argv,
                           {},
                           [output, mutex](const std::string& line) {
                             std::lock_guard lock(*mutex);
                             *output += line + "\n";
                           },
                           {}});
  auto status = p.wait_for(30s);
  if (!status) return p.stop();
  std::lock_guard lock(*mutex);
  return *status;
}

TEST(OperatorCli, StoresThePositionAndMovesBackToItByName) {
  const std::string file = (std::filesystem::path(::testing::TempDir()) /
                            ("op_positions_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  std::filesystem::remove(file);
  runtime::Participant participant(
      runtime::ParticipantOptions{"fake_gateway", test::domain_id(), "", "vigor_participant"});
  runtime::Publisher<msg::JointState> joints(participant, "robot/joint_state",
                                             runtime::QosKind::kState);
  std::mutex mutex;
  std::vector<msg::OperatorCommand> commands;
  runtime::Subscriber<msg::OperatorCommand> command_sub(
      participant, "operator/command", runtime::QosKind::kEvent,
      [&](const msg::OperatorCommand& m, const runtime::SampleMeta&) {
        std::lock_guard lock(mutex);
        commands.push_back(m);
      });
  const std::vector<double> q = {0.1, -0.45, -1.85, 0.02, -0.75, 0.3, 0.0};
  std::atomic<bool> publishing{true};
  std::thread pub([&] {
    uint64_t seq = 0;
    while (publishing) {
      msg::JointState js;
      js.header().seq(++seq);
      js.header().stamp_ns(runtime::now_ns());
      js.position(q);
      joints.publish(js);
      std::this_thread::sleep_for(10ms);
    }
  });
  std::string out;
  auto status = run_op({"store-position", "weld_start", "--positions", file}, &out);
  EXPECT_TRUE(status.success()) << out;
  const auto stored = operator_tool::StoredPositions::load(file).get("weld_start");
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(stored[i], q[i]);

  out.clear();
  status = run_op({"move-to", "weld_start", "--positions", file}, &out);
  EXPECT_TRUE(status.success()) << out;
  ASSERT_TRUE(test::eventually([&] {
    std::lock_guard lock(mutex);
    return !commands.empty();
  }));
  {
    std::lock_guard lock(mutex);
    ASSERT_EQ(commands.size(), 1u);
    EXPECT_EQ(commands[0].action(), msg::OP_MOVE_TO);
    EXPECT_EQ(commands[0].target().to_string(), "robot_gateway");
    ASSERT_EQ(commands[0].values().size(), 6u);
    for (size_t i = 0; i < 6; ++i) EXPECT_EQ(commands[0].values()[i], q[i]);
  }

  out.clear();
  status = run_op({"move-to", "nowhere", "--positions", file}, &out);
  EXPECT_FALSE(status.success());
  EXPECT_NE(out.find("no stored position 'nowhere' (known: weld_start)"), std::string::npos) << out;
  out.clear();
  status = run_op({"move-to", "0", "0", "nan", "0", "0", "0"}, &out);
  EXPECT_FALSE(status.success());
  EXPECT_NE(out.find("'nan' is not a finite joint angle"), std::string::npos) << out;
  std::this_thread::sleep_for(300ms);
  publishing = false;
  pub.join();
  std::lock_guard lock(mutex);
  EXPECT_EQ(commands.size(), 1u) << "a refused move-to was sent";
}

}  // namespace
}  // namespace vigor
