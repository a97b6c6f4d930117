#include "app/cache_key.hpp"

#include <fmt/format.h>
#include <nettle/sha2.h>

#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <vector>

namespace flexgrip::app {

namespace {

std::string hex(const std::uint8_t* digest) {
  std::string out;
  for (int i = 0; i < SHA256_DIGEST_SIZE; ++i) out += fmt::format("{:02x}", digest[i]);
  return out;
}

}  // namespace

std::string sha256(const std::string& text) {
  sha256_ctx c;
  sha256_init(&c);
  sha256_update(&c, text.size(), reinterpret_cast<const std::uint8_t*>(text.data()));
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&c, SHA256_DIGEST_SIZE, digest);
  return hex(digest);
}

const std::string& build_id() {
  static const std::string id = [] {
    std::ifstream f("/proc/self/exe", std::ios::binary);
    if (!f) return std::string();
    sha256_ctx c;
    sha256_init(&c);
    std::vector<char> buf(1 << 16);
    while (f.read(buf.data(), static_cast<std::streamsize>(buf.size())) || f.gcount() > 0)
      sha256_update(&c, static_cast<std::size_t>(f.gcount()), reinterpret_cast<const std::uint8_t*>(buf.data()));
    std::uint8_t digest[SHA256_DIGEST_SIZE];
    sha256_digest(&c, SHA256_DIGEST_SIZE, digest);
    return hex(digest);
  }();
  return id;
}

std::filesystem::path default_cache_dir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "flexgrip";
  if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "flexgrip";
  return {};
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json provenance(const std::string& study_source, const std::string& study_text) {
  return {{"flexgrip_version", FLEXGRIP_VERSION},
          {"build_id", build_id()},
          {"source_commit", source_commit()},
          {"source_modified", std::string(source_commit()).ends_with("-dirty")},
          {"created", utc_now()},
          {"study", study_source},
          {"input_hash", sha256(study_text)},
          {"input_hash_algorithm", "sha256"}};
}

}  // namespace flexgrip::app
