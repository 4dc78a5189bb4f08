#pragma once
// The shell commands a Markdown file shows, read from its fenced code blocks, for the test that
// runs every command of the documentation (test_doc_commands.cpp).
//
// Blocks tagged `sh`, `bash` or `shell` are commands, one per line (a trailing `\` continues
// it); `console` blocks are commands after a `$ ` prompt, their other lines the output shown.
// Every other tag (`text`, `yaml`, ...) shows no command. A fence without a tag and an indented
// code block are refused, so that no command hides from the test.
#include <string>
#include <vector>

namespace vigor::docs {

struct Command {
  std::string text;  // as written: its comment removed, blanks outside quotes collapsed
  int line = 0;      // where it starts, 1-based
};

struct CodeBlock {
  std::string file;
  int line = 0;  // of the opening fence
  std::string language;
  std::vector<Command> commands;
};

struct MarkdownCode {
  std::vector<CodeBlock> blocks;
  std::vector<std::string> problems;  // "FILE:LINE: what is wrong"
};

MarkdownCode extract_code(const std::string& file, const std::string& text);

// A shell line without its comment (a `#` at the start or after a blank, outside quotes) and
// with every run of blanks outside quotes made one space, trimmed.
std::string normalize_command(const std::string& line);

// The same program asked for its usage instead: leading VAR=value assignments dropped, the
// program, its subcommand when the program is the `vigor` dispatcher, then `--help`.
std::string help_form(const std::string& command);

}  // namespace vigor::docs
