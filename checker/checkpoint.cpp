#include "checker/checkpoint.hpp"

#include <xxhash.h>

#include <array>
#include <cstring>
#include <new>

namespace sortcheck::checker {

namespace fs = std::filesystem;

struct Checksum::State {
  XXH3_state_t* xxh = XXH3_createState();
  ~State() { XXH3_freeState(xxh); }
};

Checksum::Checksum() : state_(std::make_unique<State>()) {
  if (state_->xxh == nullptr) throw std::bad_alloc();
  XXH3_64bits_reset(state_->xxh);
}
Checksum::~Checksum() = default;

void Checksum::update(std::span<const std::uint8_t> bytes) {
  XXH3_64bits_update(state_->xxh, bytes.data(), bytes.size());
}

std::uint64_t Checksum::digest() const { return XXH3_64bits_digest(state_->xxh); }

namespace {

constexpr std::size_t checksum_bytes = 8;

[[nodiscard]] std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace

CheckpointWriter::CheckpointWriter(fs::path path, std::string_view fingerprint)
    : path_(std::move(path)) {
  try {
    file_.emplace(path_);
  } catch (const OutputError& e) {
    fail(e);
  }
  buffer_.reserve(buffer_bytes);
  buffer_.assign(checkpoint_magic.begin(), checkpoint_magic.end());
  bytes(as_bytes(fingerprint));
}

void CheckpointWriter::bytes(std::span<const std::uint8_t> b) {
  number(b.size());
  while (!b.empty()) {
    if (buffer_.size() == buffer_bytes) flush();
    const std::size_t n = std::min(b.size(), buffer_bytes - buffer_.size());
    buffer_.insert(buffer_.end(), b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    b = b.subspan(n);
  }
}

void CheckpointWriter::flush() {
  checksum_.update(buffer_);
  try {
    file_->write(buffer_);
  } catch (const OutputError& e) {
    fail(e);
  }
  buffer_.clear();
}

void CheckpointWriter::commit() {
  flush();
  std::uint64_t sum = checksum_.digest();
  std::array<std::uint8_t, checksum_bytes> tail{};
  for (auto& b : tail) {
    b = static_cast<std::uint8_t>(sum & 0xFF);
    sum >>= 8;
  }
  try {
    file_->write(tail);
    file_->commit();
  } catch (const OutputError& e) {
    fail(e);
  }
}

void CheckpointWriter::fail(const OutputError& e) const {
  throw CheckpointError(path_.string() + ": cannot write the checkpoint (" + e.reason() + ")");
}

CheckpointReader::CheckpointReader(const fs::path& path, std::string_view fingerprint)
    : path_(path.string()) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw CheckpointError(path_ + ": cannot read the checkpoint (not a regular file)");
  const std::uintmax_t size = fs::file_size(path, ec);
  in_.open(path, std::ios::binary);
  if (ec || !in_) throw CheckpointError(path_ + ": cannot read the checkpoint");
  std::string magic(checkpoint_magic.size(), '\0');
  if (size < magic.size() + checksum_bytes ||
      !in_.read(magic.data(), static_cast<std::streamsize>(magic.size())) ||
      magic != checkpoint_magic) {
    constexpr std::string_view family = "sortcheck-checkpoint ";
    if (magic.starts_with(family) && magic.back() == '\n')
      throw CheckpointError(path_ + ": a checkpoint of format " +
                            magic.substr(family.size(), magic.size() - family.size() - 1) +
                            "; this sortcheck reads format 2");
    throw CheckpointError(path_ + ": not a sortcheck checkpoint");
  }
  // The checksum, over the whole file, before anything is parsed.
  Checksum sum;
  sum.update(as_bytes(magic));
  buffer_.resize(std::size_t{1} << 16);
  for (std::uint64_t left = size - magic.size() - checksum_bytes; left > 0;) {
    const auto n = static_cast<std::streamsize>(std::min<std::uint64_t>(left, buffer_.size()));
    if (!in_.read(reinterpret_cast<char*>(buffer_.data()), n)) fail("cannot be read whole");
    sum.update(std::span(buffer_.data(), static_cast<std::size_t>(n)));
    left -= static_cast<std::uint64_t>(n);
  }
  std::array<unsigned char, checksum_bytes> tail{};
  if (!in_.read(reinterpret_cast<char*>(tail.data()), tail.size())) fail("cannot be read whole");
  std::uint64_t stored = 0;
  for (std::size_t i = checksum_bytes; i-- > 0;) stored = stored << 8 | tail[i];
  if (stored != sum.digest()) fail("its checksum does not match its contents");
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(magic.size()));
  unread_ = size - magic.size() - checksum_bytes;
  buffer_.clear();
  std::vector<std::uint8_t> saved;
  bytes(saved);
  if (std::string_view(reinterpret_cast<const char*>(saved.data()), saved.size()) != fingerprint)
    throw CheckpointError(path_ +
                          ": a checkpoint of another search (scenario, strategy set, semantics, "
                          "readings, properties or search options differ)");
}

bool CheckpointReader::refill() {
  if (unread_ == 0) return false;
  buffer_.resize(static_cast<std::size_t>(std::min<std::uint64_t>(unread_, std::size_t{1} << 16)));
  if (!in_.read(reinterpret_cast<char*>(buffer_.data()),
                static_cast<std::streamsize>(buffer_.size())))
    fail("cannot be read whole");
  unread_ -= buffer_.size();
  pos_ = 0;
  return true;
}

void CheckpointReader::bytes(std::vector<std::uint8_t>& out) {
  const auto n = static_cast<std::size_t>(count_below(std::uint64_t{1} << 32, 1, "a byte string"));
  out.resize(n);
  for (std::size_t done = 0; done < n;) {
    if (pos_ == buffer_.size() && !refill()) fail("cut short");
    const std::size_t k = std::min(n - done, buffer_.size() - pos_);
    std::memcpy(out.data() + done, buffer_.data() + pos_, k);
    pos_ += k;
    done += k;
  }
}

void CheckpointReader::fail(std::string_view what) const {
  throw CheckpointError(path_ + ": a damaged checkpoint (" + std::string(what) + ")");
}

}  // namespace sortcheck::checker
