// The README's command-line reference matches the program: the same subcommands, and for each
// the same long options, as `ctxsar <subcommand> --help` prints them (CLI11's OPTIONS and
// SUBCOMMANDS sections). An extra on either side fails, so the two cannot drift apart.
//
// The reference is the first ``` block after README's "## The command line" heading. A line that
// starts with `ctxsar` names a subcommand (its lower-case words) and options (`--name` tokens); a
// following line that starts with `[` or `--` continues its options. Text after a gap of three
// or more spaces is the description and is not read. `--help` is every command's and not listed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using Options = std::set<std::string>;
/// "experiment sweep" -> its long options; "" is the program itself.
using Reference = std::map<std::string, Options>;

bool isLower(char c) { return c >= 'a' && c <= 'z'; }

/// Every `--name` token of `text` (name: a lower-case letter, then letters, digits and '-').
Options longOptions(const std::string& text) {
  Options out;
  for (std::size_t i = text.find("--"); i != std::string::npos; i = text.find("--", i + 2)) {
    std::size_t end = i + 2;
    if (end >= text.size() || !isLower(text[end])) continue;
    while (end < text.size() &&
           (isLower(text[end]) || std::isdigit(static_cast<unsigned char>(text[end])) ||
            text[end] == '-'))
      ++end;
    const std::string option = text.substr(i, end - i);
    if (option != "--help") out.insert(option);
    i = end - 2;
  }
  return out;
}

/// The synopsis part of a reference line, without its indent: up to the first gap of three spaces.
std::string synopsis(const std::string& line) {
  const auto first = line.find_first_not_of(' ');
  if (first == std::string::npos) return "";
  return line.substr(first, line.find("   ", first) - first);
}

Reference readmeReference() {
  std::ifstream in(std::string(CTXSAR_SOURCE_DIR) + "/README.md");
  EXPECT_TRUE(in) << "README.md";
  std::string line;
  while (std::getline(in, line) && line != "## The command line") {
  }
  while (std::getline(in, line) && line.rfind("```", 0) != 0) {
  }
  Reference ref;
  std::string current;
  bool in_command = false;
  while (std::getline(in, line) && line.rfind("```", 0) != 0) {
    const std::string s = synopsis(line);
    if (s.rfind("ctxsar", 0) == 0) {
      std::istringstream words(s.substr(6));
      std::string word, path;
      while (words >> word && std::all_of(word.begin(), word.end(), isLower)) {
        path += (path.empty() ? "" : " ") + word;
      }
      current = path;
      ref[current].merge(longOptions(s));
      in_command = true;
      continue;
    }
    if (in_command && (s.rfind("[", 0) == 0 || s.rfind("--", 0) == 0)) {
      ref[current].merge(longOptions(s));
    } else {
      in_command = false;
    }
  }
  // Every prefix of a subcommand is a command too ("experiment" of "experiment merge").
  std::vector<std::string> paths;
  for (const auto& [path, _] : ref) paths.push_back(path);
  for (const auto& path : paths) {
    for (auto space = path.find(' '); space != std::string::npos;
         space = path.find(' ', space + 1)) {
      ref[path.substr(0, space)];
    }
  }
  ref[""];
  return ref;
}

std::string helpOf(const std::string& path) {
  // Built piece by piece: GCC 12 warns falsely on "literal" + std::string&& (bug 105651).
  std::string cmd = "'";
  cmd += CTXSAR_BINARY;
  cmd += "'";
  if (!path.empty()) cmd += " " + path;
  cmd += " --help 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  EXPECT_TRUE(pipe) << cmd;
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  return out;
}

struct Help {
  Options options;
  std::set<std::string> subcommands;
};

/// CLI11 2.1's help: "Options:" then "  -h,--help  text", "  --runs UINT  text"; "Subcommands:"
/// then "  merge  text". Only the first column of each entry is read.
Help parseHelp(const std::string& text) {
  Help h;
  std::istringstream in(text);
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ') {
      section = line;
      continue;
    }
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (section == "Options:" && first[0] == '-') {
      h.options.merge(longOptions(first));
    } else if (section == "Subcommands:") {
      h.subcommands.insert(first);
    }
  }
  return h;
}

std::string join(const std::set<std::string>& s) {
  std::string out;
  for (const auto& x : s) out += (out.empty() ? "" : " ") + x;
  return out;
}

std::set<std::string> minus(const std::set<std::string>& a, const std::set<std::string>& b) {
  std::set<std::string> out;
  for (const auto& x : a) {
    if (!b.count(x)) out.insert(x);
  }
  return out;
}

}  // namespace

TEST(ReadmeReference, IsReadFromTheReadme) {
  const Reference ref = readmeReference();
  ASSERT_TRUE(ref.count("rules lint"))
      << "no `ctxsar rules lint` line in README's command-line block";
  EXPECT_TRUE(ref.at("rules lint").count("--trusted"));
  EXPECT_TRUE(ref.count("experiment"));  // a prefix of "experiment merge" is a command too
}

TEST(ReadmeReference, HelpIsParsed) {
  const Help h = parseHelp(helpOf(""));
  EXPECT_TRUE(h.subcommands.count("rules")) << helpOf("");
  EXPECT_TRUE(h.options.count("--version")) << helpOf("");
}

TEST(ReadmeReference, ListsEverySubcommandAndLongOptionOfTheProgramAndNothingElse) {
  const Reference ref = readmeReference();
  std::set<std::string> seen;
  std::vector<std::string> pending = {""};
  while (!pending.empty()) {
    const std::string path = pending.back();
    pending.pop_back();
    seen.insert(path);
    const Help h = parseHelp(helpOf(path));
    const std::string name = path.empty() ? "ctxsar" : "ctxsar " + path;
    std::set<std::string> readme_subcommands;
    for (const auto& [p, _] : ref) {
      const std::string prefix = path.empty() ? "" : path + " ";
      if (p.size() > prefix.size() && p.compare(0, prefix.size(), prefix) == 0 &&
          p.find(' ', prefix.size()) == std::string::npos) {
        readme_subcommands.insert(p.substr(prefix.size()));
      }
    }
    EXPECT_EQ(join(minus(h.subcommands, readme_subcommands)), "")
        << name << ": subcommands in --help but not in README.md";
    EXPECT_EQ(join(minus(readme_subcommands, h.subcommands)), "")
        << name << ": subcommands in README.md but not in --help";
    const Options readme_options = ref.count(path) ? ref.at(path) : Options{};
    EXPECT_EQ(join(minus(h.options, readme_options)), "")
        << name << ": options in --help but not in README.md";
    EXPECT_EQ(join(minus(readme_options, h.options)), "")
        << name << ": options in README.md but not in --help";
    for (const auto& sub : h.subcommands) pending.push_back(path.empty() ? sub : path + " " + sub);
  }
  for (const auto& [p, _] : ref)
    EXPECT_TRUE(seen.count(p)) << "README.md lists `ctxsar " << p << "`, which the program lacks";
}
