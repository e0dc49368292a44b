#include "binary.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sortcheck::cli::testing {

namespace {

namespace fs = std::filesystem;

/// Appends a space and `word` as one single-quoted shell word.
void append_word(std::string& command, const std::string& word) {
  command += " '";
  for (const char c : word) {
    if (c == '\'') command += "'\\'";
    command.push_back(c);
  }
  command.push_back('\'');
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("sortcheck-cli-tests-" + std::to_string(::getpid()));
  TempDir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

}  // namespace

const fs::path& temp_dir() {
  static const TempDir dir;
  return dir.path;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

Run run(const std::vector<std::string>& args) {
  const fs::path out = temp_dir() / "stdout.txt";
  const fs::path err = temp_dir() / "stderr.txt";
  std::string command;
  append_word(command, SORTCHECK_BINARY);
  for (const auto& a : args) append_word(command, a);
  command += " >";
  append_word(command, out.string());
  command += " 2>";
  append_word(command, err.string());
  const int status = std::system(command.c_str());
  return {.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1,
          .out = read_text(out),
          .err = read_text(err)};
}

std::vector<fs::path> example_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(SORTCHECK_EXAMPLES_DIR))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string example(const std::string& name) {
  return (fs::path(SORTCHECK_EXAMPLES_DIR) / name).string();
}
std::string data_file(const std::string& name) {
  return (fs::path(SORTCHECK_DATA_DIR) / name).string();
}

}  // namespace sortcheck::cli::testing
