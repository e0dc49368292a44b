#include "cli/files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "checker/output_file.hpp"
#include "cli/commands.hpp"
#include "config/toml_shape.hpp"

namespace sortcheck::cli {

namespace fs = std::filesystem;

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw UsageError(path + ": not a readable file");
  if (const auto size = fs::file_size(path, ec); !ec && size > config::max_file_bytes)
    throw UsageError(fmt::format("{}: {} bytes: files of at most {} bytes are read", path, size,
                                 config::max_file_bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const std::string& path, const std::string& text) {
  try {
    checker::OutputFile file(path);
    file.write(text);
    file.commit();
  } catch (const checker::OutputError& e) {
    throw UsageError(e.what());
  }
}

namespace {

/// Creates and removes a file in `dir`: the one sure test that an output can be made there
/// (access() lets root through on a read-only mount, and in /proc).
void probe(const Output& o, const fs::path& dir) {
  std::string name = (dir / ".sortcheck-probe.XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw UsageError(fmt::format("{} {}: cannot write in {}: {}", o.option, o.path, dir.string(),
                                 std::strerror(errno)));
  ::close(fd);
  ::unlink(name.c_str());
}

}  // namespace

void check_outputs(std::initializer_list<Output> outputs,
                   std::initializer_list<std::string> inputs) {
  std::vector<fs::path> seen;
  for (const Output& o : outputs) {
    if (o.path.empty()) continue;
    std::error_code ec;
    const fs::path p(o.path);
    if (fs::is_directory(p, ec))
      throw UsageError(fmt::format("{} {}: is a directory", o.option, o.path));
    for (const std::string& input : inputs)
      if (fs::exists(p, ec) && fs::equivalent(p, input, ec))
        throw UsageError(fmt::format("{} {}: would overwrite the input file", o.option, o.path));
    fs::path target;
    try {
      target = checker::output_target(p);
    } catch (const checker::OutputError& e) {
      throw UsageError(fmt::format("{} {}", o.option, e.what()));
    }
    if (checker::written_in_place(target)) {  // A device or FIFO: it may be named twice.
      if (::access(target.c_str(), W_OK) != 0)
        throw UsageError(
            fmt::format("{} {}: cannot write: {}", o.option, o.path, std::strerror(errno)));
      continue;
    }
    const fs::path dir = checker::directory_of(target);
    if (!fs::is_directory(dir, ec))
      throw UsageError(fmt::format("{} {}: no directory {}", o.option, o.path, dir.string()));
    probe(o, dir);
    const fs::path full = fs::weakly_canonical(target, ec);
    for (const fs::path& other : seen)
      if (other == full)
        throw UsageError(fmt::format("{} {}: named for two outputs", o.option, o.path));
    seen.push_back(full);
  }
}

void check_output_dir(const char* option, const std::string& dir) {
  std::error_code ec;
  fs::path p(dir);
  if (fs::exists(p, ec) && !fs::is_directory(p, ec))
    throw UsageError(fmt::format("{} {}: not a directory", option, dir));
  // The nearest existing ancestor must be a directory we may write (it is made on demand).
  p = fs::absolute(p, ec);
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec) || ::access(p.c_str(), W_OK | X_OK) != 0)
    throw UsageError(fmt::format("{} {}: cannot write in {}", option, dir, p.string()));
}

bool flush_stdout() {
  std::cout.flush();
  return static_cast<bool>(std::cout) && std::fflush(stdout) == 0 && !std::ferror(stdout);
}

}  // namespace sortcheck::cli
