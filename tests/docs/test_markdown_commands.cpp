// What the doc test reads as a command, and what it refuses.
#include <gtest/gtest.h>

#include "markdown_commands.hpp"

namespace vigor::docs {
namespace {

TEST(MarkdownCommands, ShBlocksGiveOneCommandPerLineWithoutComments) {
  const auto code = extract_code("a.md",
                                 "Intro\n\n```sh\n"
                                 "deploy/demo.sh     # the demo\n"
                                 "\n"
                                 "# a comment line\n"
                                 "vigor op stop --reason \"a # b\"; vigor op clear\n"
                                 "build/bin/vigor launch \\\n"
                                 "  a.yaml   b.yaml\n"
                                 "```\n");
  EXPECT_TRUE(code.problems.empty()) << code.problems.front();
  ASSERT_EQ(code.blocks.size(), 1u);
  const auto& c = code.blocks[0].commands;
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].text, "deploy/demo.sh");
  EXPECT_EQ(c[0].line, 4);
  EXPECT_EQ(c[1].text, "vigor op stop --reason \"a # b\"; vigor op clear");
  EXPECT_EQ(c[2].text, "build/bin/vigor launch a.yaml b.yaml");
  EXPECT_EQ(c[2].line, 8);
}

TEST(MarkdownCommands, ConsoleBlocksGiveThePromptedLinesOnly) {
  const auto code = extract_code("a.md",
                                 "```console\n$ build/bin/x --json   # 40 s\n{\"a\":1}\n```\n"
                                 "```text\n$ not a command\n```\n```yaml\nkey: 1\n```\n");
  EXPECT_TRUE(code.problems.empty());
  ASSERT_EQ(code.blocks.size(), 3u);
  ASSERT_EQ(code.blocks[0].commands.size(), 1u);
  EXPECT_EQ(code.blocks[0].commands[0].text, "build/bin/x --json");
  EXPECT_TRUE(code.blocks[1].commands.empty());
  EXPECT_TRUE(code.blocks[2].commands.empty());
}

TEST(MarkdownCommands, UntaggedAndIndentedBlocksAreRefusedNamingTheLine) {
  const auto code = extract_code("b.md", "text\n\n    build/bin/vigor op arm\n\n```\nx\n```\n");
  ASSERT_EQ(code.problems.size(), 2u);
  EXPECT_NE(code.problems[0].find("b.md:3: an indented code block"), std::string::npos)
      << code.problems[0];
  EXPECT_NE(code.problems[1].find("b.md:5: a fenced block without a language"), std::string::npos)
      << code.problems[1];
  EXPECT_FALSE(extract_code("c.md", "```console\noutput only\n```\n").problems.empty());
  EXPECT_FALSE(extract_code("d.md", "```sh\nnever closed\n").problems.empty());
}

TEST(MarkdownCommands, HelpFormKeepsTheProgramAndVigorsSubcommand) {
  EXPECT_EQ(help_form("deploy/demo.sh"), "deploy/demo.sh --help");
  EXPECT_EQ(help_form("VIGOR_RUN_DIR=x A=1 build/bin/vigor launch a.yaml b.yaml"),
            "build/bin/vigor launch --help");
  EXPECT_EQ(help_form("vigor --domain 3"), "vigor --help");
  EXPECT_EQ(help_form("build/bin/vigor_experiment tracker_vs_visp --json"),
            "build/bin/vigor_experiment --help");
  EXPECT_EQ(help_form("vigor_camera_probe -d GV01 -n 300"), "vigor_camera_probe --help");
}

}  // namespace
}  // namespace vigor::docs
