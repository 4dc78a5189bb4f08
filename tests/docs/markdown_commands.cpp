#include "markdown_commands.hpp"

#include <optional>
#include <regex>
#include <set>
#include <sstream>

namespace vigor::docs {
namespace {

const std::set<std::string> kCommandLanguages = {"sh", "bash", "shell"};

bool blank(const std::string& s) { return s.find_first_not_of(" \t") == std::string::npos; }

std::string where(const std::string& file, int line) { return file + ":" + std::to_string(line); }

}  // namespace

std::string normalize_command(const std::string& line) {
  std::string out;
  char quote = 0;
  bool pending_space = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote == 0) {
      if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) break;
      if (c == ' ' || c == '\t') {
        pending_space = !out.empty();
        continue;
      }
      if (c == '\'' || c == '"') quote = c;
    } else if (c == quote) {
      quote = 0;
    }
    if (pending_space) out += ' ';
    pending_space = false;
    out += c;
  }
  return out;
}

std::string help_form(const std::string& command) {
  std::istringstream words(command);
  static const std::regex assignment("[A-Za-z_][A-Za-z0-9_]*=.*");
  std::string word;
  while (words >> word && std::regex_match(word, assignment)) {
  }
  std::string help = word;
  const std::string name = word.substr(word.find_last_of('/') + 1);
  if (name == "vigor" && words >> word && word[0] != '-') help += " " + word;
  return help + " --help";
}

MarkdownCode extract_code(const std::string& file, const std::string& text) {
  MarkdownCode result;
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);

  static const std::regex fence("^ {0,3}(`{3,})\\s*([^`\\s]*)\\s*$");
  std::optional<CodeBlock> block;
  size_t fence_length = 0;
  std::string pending;  // a command continued by a trailing backslash
  int pending_line = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int number = static_cast<int>(i) + 1;
    std::smatch m;
    if (std::regex_match(line, m, fence)) {
      if (!block) {
        block = CodeBlock{file, number, m[2].str(), {}};
        fence_length = m[1].length();
        if (block->language.empty()) {
          result.problems.push_back(where(file, number) +
                                    ": a fenced block without a language: `sh` for commands, "
                                    "`console` for commands with their output, else `text`");
        }
        continue;
      }
      if (m[2].str().empty() && static_cast<size_t>(m[1].length()) >= fence_length) {
        if (!pending.empty()) {
          result.problems.push_back(where(file, pending_line) + ": the command ends in `\\`");
        }
        if (block->language == "console" && block->commands.empty()) {
          result.problems.push_back(where(file, block->line) +
                                    ": a `console` block without a `$ ` command: use `text`");
        }
        result.blocks.push_back(std::move(*block));
        block.reset();
        pending.clear();
        continue;
      }
    }
    if (!block) {
      if (line.rfind("    ", 0) == 0 && !blank(line) && i > 0 && blank(lines[i - 1])) {
        result.problems.push_back(where(file, number) +
                                  ": an indented code block: fence it (```sh for commands, "
                                  "```text otherwise) so that the doc test sees it");
      }
      continue;
    }
    std::string command;
    if (kCommandLanguages.count(block->language)) {
      command = line;
    } else if (block->language == "console" && line.rfind("$ ", 0) == 0) {
      command = line.substr(2);
    } else {
      continue;
    }
    const std::string normalized = normalize_command(command);
    if (pending.empty() && normalized.empty()) continue;
    if (pending.empty()) pending_line = number;
    if (!normalized.empty() && normalized.back() == '\\') {
      pending += normalized.substr(0, normalized.size() - 1) + " ";
      continue;
    }
    block->commands.push_back({normalize_command(pending + normalized), pending_line});
    pending.clear();
  }
  if (block) result.problems.push_back(where(file, block->line) + ": the block is never closed");
  return result;
}

}  // namespace vigor::docs
