#include "dosator/io/digest.hpp"

#define XXH_INLINE_ALL // header-only: no link dependency for dosator_io's users
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#include <xxhash.h>
#pragma GCC diagnostic pop

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

namespace dosator {

namespace {

Digest from_xxh(XXH128_hash_t h) {
  return Digest{h.high64, h.low64};
}

struct StateDeleter {
  void operator()(XXH3_state_t* s) const { XXH3_freeState(s); }
};

} // namespace

std::string Digest::hex() const {
  std::array<char, 33> text{};
  std::snprintf(text.data(), text.size(), "%016llx%016llx", static_cast<unsigned long long>(high),
                static_cast<unsigned long long>(low));
  return std::string(text.data(), 32);
}

Digest Digest::from_hex(const std::string& text) {
  if (text.size() != 32 || text.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::invalid_argument("not a digest (32 lower-case hex digits): '" + text + "'");
  return Digest{std::stoull(text.substr(0, 16), nullptr, 16), std::stoull(text.substr(16), nullptr, 16)};
}

Digest digest_bytes(const void* data, std::size_t size) {
  return from_xxh(XXH3_128bits(data, size));
}

Digest file_digest(const std::filesystem::path& path, std::uint64_t offset) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading: " + std::strerror(errno));
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot read its size: " + ec.message());
  if (size < offset)
    throw std::runtime_error(path.string() + ": shorter (" + std::to_string(size) + " bytes) than " +
                             std::to_string(offset) + " bytes");
  in.seekg(static_cast<std::streamoff>(offset));
  const std::unique_ptr<XXH3_state_t, StateDeleter> state(XXH3_createState());
  if (!state || XXH3_128bits_reset(state.get()) != XXH_OK) throw std::runtime_error("xxHash: cannot start");
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got > 0) XXH3_128bits_update(state.get(), buffer.data(), got);
  }
  if (in.bad()) throw std::runtime_error(path.string() + ": read error");
  return from_xxh(XXH3_128bits_digest(state.get()));
}

} // namespace dosator
