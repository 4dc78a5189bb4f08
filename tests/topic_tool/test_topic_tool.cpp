// vigor_topic against a publisher in another process: list shows the topic and its type, echo
// prints decoded samples, hz measures the publisher's rate.
#include <gtest/gtest.h>

#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/test_env.hpp"

using vigor::runtime::ChildProcess;
using vigor::runtime::ExitStatus;
using vigor::runtime::ProcessSpec;
using Json = nlohmann::json;

namespace {

using Lines = vigor::test::OutputLines;

std::string domain() { return std::to_string(vigor::test::domain_id()); }

class TopicTool : public ::testing::Test {
 protected:
  void TearDown() override {
    for (auto& p : publishers_) {
      const ExitStatus s = p->stop();
      EXPECT_TRUE(s.success()) << "test publisher: " << s.describe();
    }
  }

  void start_publisher(const std::string& topic, const std::string& type, double rate_hz) {
    publishers_.push_back(std::make_unique<ChildProcess>(ProcessSpec{
        {vigor::test::bin("vigor_test_topic_publisher"), "--domain", domain(), "--topic", topic,
         "--type", type, "--rate", std::to_string(rate_hz), "--name", "tt_publisher"},
        {},
        publisher_output_.sink(),
        {}}));
  }

  // Runs vigor_topic to its end (killed after `timeout`); its lines in `out`.
  ExitStatus topic(std::vector<std::string> args, Lines& out,
                   std::chrono::seconds timeout = std::chrono::seconds(40)) {
    args.insert(args.begin(), vigor::test::bin("vigor_topic"));
    args.push_back("--domain");
    args.push_back(domain());
    ChildProcess tool(ProcessSpec{args, {}, out.sink(), {}});
    if (auto status = tool.wait_for(timeout)) return *status;
    ADD_FAILURE() << "vigor_topic did not finish within " << timeout.count() << " s:\n"
                  << out.dump();
    return tool.stop();
  }

  static std::vector<Json> json_lines(Lines& out) {
    std::vector<Json> objects;
    for (const auto& l : out.get()) {
      if (!l.empty() && l[0] == '{') objects.push_back(Json::parse(l));
    }
    return objects;
  }

  Lines publisher_output_;
  std::vector<std::unique_ptr<ChildProcess>> publishers_;
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

}  // namespace

// --wait 4: a participant started right after another exited can be heard only at the next
// announcement of the others (Fast DDS: every 3 s by default).
TEST_F(TopicTool, ListShowsTopicTypeAndEndpoints) {
  start_publisher("rt/tt/list_pose", "pose", 20);
  Lines out;
  ASSERT_TRUE(topic({"list", "--wait", "4"}, out).success()) << out.dump();
  bool found = false;
  for (const auto& line : out.get()) {
    const auto w = words(line);
    if (w.size() == 4 && w[0] == "rt/tt/list_pose") {
      found = true;
      EXPECT_EQ(w[1], "vigor::msg::TrackedPose");
      EXPECT_EQ(w[2], "1") << "writers";
      EXPECT_EQ(w[3], "0") << "readers";
    }
  }
  EXPECT_TRUE(found) << out.dump();

  Lines verbose;
  ASSERT_TRUE(topic({"list", "-v", "--wait", "4"}, verbose).success());
  EXPECT_NE(verbose.dump().find("    writer  tt_publisher  reliable volatile  "), std::string::npos)
      << verbose.dump();

  Lines json;
  ASSERT_TRUE(topic({"list", "--json", "--wait", "4"}, json).success());
  bool in_json = false;
  for (const auto& t : json_lines(json)) {
    if (t["topic"] != "rt/tt/list_pose") continue;
    in_json = true;
    EXPECT_EQ(t["type"], "vigor::msg::TrackedPose");
    ASSERT_EQ(t["writers"].size(), 1u);
    EXPECT_EQ(t["writers"][0]["participant"], "tt_publisher");
  }
  EXPECT_TRUE(in_json) << json.dump();
}

TEST_F(TopicTool, EchoPrintsDecodedSamplesOneALine) {
  start_publisher("rt/tt/echo_pose", "pose", 20);
  Lines out;
  ASSERT_TRUE(topic({"echo", "rt/tt/echo_pose", "--count", "3", "--timeout", "20"}, out).success())
      << out.dump();
  const auto samples = json_lines(out);
  ASSERT_EQ(samples.size(), 3u) << out.dump();
  for (size_t i = 0; i < samples.size(); ++i) {
    const Json& s = samples[i];
    EXPECT_EQ(s["child_frame_id"], "ship_part");
    EXPECT_EQ(s["image_seq"], 1234);
    EXPECT_EQ(s["translation"], Json::parse("[0.01, -0.02, 0.3]"));
    EXPECT_EQ(s["rotation"][3], 0.92387953251);
    EXPECT_EQ(s["covariance"].size(), 36u);
    EXPECT_EQ(s["nodes_matched"], 380);
    EXPECT_EQ(s["status"], "TRACKING_LOST");
    EXPECT_EQ(s["reason"], "too few inliers");
    EXPECT_EQ(s["header"]["frame_id"], "frame_3");
    EXPECT_GT(s["header"]["stamp_ns"].get<int64_t>(), 1600000000000000000LL);
    if (i > 0) {
      EXPECT_GT(s["header"]["seq"], samples[i - 1]["header"]["seq"]);
    }
  }
}

TEST_F(TopicTool, EchoOneFieldAndSummarisedImages) {
  start_publisher("rt/tt/field_pose", "pose", 20);
  start_publisher("rt/tt/image", "image", 20);
  Lines field;
  ASSERT_TRUE(
      topic({"echo", "rt/tt/field_pose", "-n", "2", "--field", "translation[2]", "--timeout", "20"},
            field)
          .success())
      << field.dump();
  const auto values = field.get();
  EXPECT_EQ(std::count(values.begin(), values.end(), "0.3"), 2) << field.dump();

  Lines image;
  ASSERT_TRUE(topic({"echo", "rt/tt/image", "-n", "1", "--timeout", "20"}, image).success())
      << image.dump();
  const auto frames = json_lines(image);
  ASSERT_EQ(frames.size(), 1u) << image.dump();
  EXPECT_EQ(frames[0]["encoding"], "mono8");
  EXPECT_EQ(frames[0]["data"]["length"], 64 * 48);
  EXPECT_EQ(frames[0]["data"]["head"][1], 7);
}

TEST_F(TopicTool, HzMeasuresThePublishersRate) {
  start_publisher("rt/tt/hz_pose", "pose", 50);
  Lines out;
  ASSERT_TRUE(
      topic({"hz", "rt/tt/hz_pose", "--json", "--count", "3", "--timeout", "20"}, out).success())
      << out.dump();
  const auto reports = json_lines(out);
  ASSERT_EQ(reports.size(), 3u) << out.dump();
  const Json& last = reports.back();
  // A check of the computation, not of the machine: tolerant.
  EXPECT_NEAR(last["rate_hz"].get<double>(), 50.0, 10.0) << out.dump();
  EXPECT_GT(last["window"].get<int>(), 40);
  EXPECT_LE(last["min_s"].get<double>(), 0.02 + 1e-3);
  EXPECT_GE(last["max_s"].get<double>(), 0.02 - 1e-3);

  Lines text;
  ASSERT_TRUE(topic({"hz", "rt/tt/hz_pose", "--count", "1", "--timeout", "20"}, text).success());
  EXPECT_NE(text.dump().find("average rate: "), std::string::npos) << text.dump();
  EXPECT_NE(text.dump().find("std dev: "), std::string::npos);
}

TEST_F(TopicTool, MissingTopicAndBadFieldAreClearErrors) {
  Lines none;
  const ExitStatus s = topic({"echo", "rt/tt/nobody", "--timeout", "1"}, none);
  EXPECT_TRUE(s.exited && s.code == 1) << s.describe();
  EXPECT_NE(none.dump().find("no writer on topic 'rt/tt/nobody' within 1 s"), std::string::npos)
      << none.dump();

  start_publisher("rt/tt/bad_field", "status", 5);
  Lines bad;
  const ExitStatus b =
      topic({"echo", "rt/tt/bad_field", "--field", "header.nope", "--timeout", "20"}, bad);
  EXPECT_TRUE(b.exited && b.code == 2) << b.describe();
  EXPECT_NE(bad.dump().find("no field 'nope' in vigor::msg::Header"), std::string::npos)
      << bad.dump();
}

TEST_F(TopicTool, HelpOnTheToolAndEverySubcommand) {
  for (std::vector<std::string> args : {std::vector<std::string>{"--help"},
                                        {"list", "--help"},
                                        {"echo", "--help"},
                                        {"hz", "--help"}}) {
    Lines out;
    const ExitStatus s = topic(args, out, std::chrono::seconds(10));
    EXPECT_TRUE(s.success()) << args[0] << ": " << s.describe();
    EXPECT_NE(out.dump().find("Usage"), std::string::npos) << out.dump();
  }
}
