#include "binary.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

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

std::string untimed(const std::string& out) {
  std::string kept;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (!line.starts_with("seconds:") && !line.starts_with("states_per_second:") &&
        !line.starts_with("peak_memory_mb:"))
      kept += line + "\n";
  return kept;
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

int start(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> words{SORTCHECK_BINARY};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, SORTCHECK_BINARY, &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (error != 0) throw std::runtime_error("cannot run " SORTCHECK_BINARY);
  return pid;
}

int signal_after(int pid, int signal, int delay_ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  ::kill(pid, signal);  // Harmless if it has ended: not waited for, the pid is still its.
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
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

nlohmann::json last_line_json(const std::string& out) {
  const std::string body = out.substr(0, out.find_last_not_of('\n') + 1);
  return nlohmann::json::parse(body.substr(body.rfind('\n') + 1));
}

}  // namespace sortcheck::cli::testing
