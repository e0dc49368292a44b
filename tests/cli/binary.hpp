#pragma once
/// Helpers for the CLI tests: running the sortcheck binary, files in a fresh temporary
/// directory, and the paths of the examples and the bad inputs in tests/cli/data/.

#include <sys/resource.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sortcheck::cli::testing {

/// What one run of the binary did.
struct Run {
  int exit = -1;  ///< The exit status, or -1 if the process did not exit normally.
  std::string out, err;
};

/// Runs SORTCHECK_BINARY with `args` (no shell interpretation) and captures both streams.
[[nodiscard]] Run run(const std::vector<std::string>& args);

/// The last line of `out` parsed as JSON: the summary `--json` prints.
[[nodiscard]] nlohmann::json last_line_json(const std::string& out);

/// Starts SORTCHECK_BINARY with `args`, its stdout to `out` and stderr to `err`; returns
/// its pid. Throws if it cannot be started.
[[nodiscard]] int start(const std::vector<std::string>& args, const std::filesystem::path& out,
                        const std::filesystem::path& err = "/dev/null");

/// Sends `signal` to the process `pid` after `delay_ms` and waits for it: its exit status,
/// or -1 if the signal (or another) ended it.
[[nodiscard]] int signal_after(int pid, int signal, int delay_ms);

/// A directory under the system temporary directory, fresh for this process and removed
/// when it ends.
[[nodiscard]] const std::filesystem::path& temp_dir();

[[nodiscard]] std::string read_text(const std::filesystem::path& file);
void write_text(const std::filesystem::path& file, const std::string& text);
/// A summary without the lines that time the run (`seconds`, `states_per_second`,
/// `peak_memory_mb`): what two runs of one search print alike.
[[nodiscard]] std::string untimed(const std::string& out);

/// The scenario files examples/*.toml, sorted.
[[nodiscard]] std::vector<std::filesystem::path> example_files();

/// Whether the binary starts under an address-space limit: AddressSanitizer's shadow
/// memory reserves terabytes of it, so its builds skip the tests that set one.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool address_space_limits_apply = false;
#else
inline constexpr bool address_space_limits_apply = true;
#endif

/// RLIMIT_AS (`ulimit -v`) at `bytes` while it lives: the commands started inherit it.
class AddressSpaceLimit {
 public:
  explicit AddressSpaceLimit(rlim_t bytes) {
    getrlimit(RLIMIT_AS, &old_);
    rlimit tight = old_;
    tight.rlim_cur = bytes;
    setrlimit(RLIMIT_AS, &tight);
  }
  ~AddressSpaceLimit() { setrlimit(RLIMIT_AS, &old_); }
  AddressSpaceLimit(const AddressSpaceLimit&) = delete;
  AddressSpaceLimit& operator=(const AddressSpaceLimit&) = delete;

 private:
  rlimit old_{};
};

[[nodiscard]] std::string example(const std::string& name);    ///< examples/NAME
[[nodiscard]] std::string data_file(const std::string& name);  ///< tests/cli/data/NAME

}  // namespace sortcheck::cli::testing
