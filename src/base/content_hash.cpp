// SPDX-License-Identifier: Apache-2.0
#include "base/content_hash.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <fmt/format.h>
#include <nettle/sha2.h>

#include "shadecast/base/error.h"

namespace shadecast {
namespace {

// GNU Nettle's SHA-256 (FIPS 180-4), on the CPU's SHA extensions where there are some
// (about 1 GB/s here). Not OpenSSL's: libcrypto's relocations and data pages cost every
// process about 115 page faults and 1.5-3 ms at start (issue 34 item 5,
// bench/RESULTS.md), Nettle's a few dozen, and OpenSSL 3 deprecates its SHA256_*
// functions while EVP's first digest loads providers and openssl.cnf.
class Sha256 {
 public:
  Sha256() { sha256_init(&ctx_); }
  void add(const void* data, size_t size) { sha256_update(&ctx_, size, static_cast<const uint8_t*>(data)); }
  std::string hex() {
    uint8_t digest[SHA256_DIGEST_SIZE];
    sha256_digest(&ctx_, sizeof digest, digest);
    std::string out;
    for (uint8_t byte : digest) out += fmt::format("{:02x}", byte);
    return out;
  }

 private:
  sha256_ctx ctx_;
};

}  // namespace

std::string sha256_of_file(const std::string& path) {
  std::unique_ptr<std::FILE, decltype(&std::fclose)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(fmt::format("{}: cannot read to hash it ({})", path, std::strerror(errno)));
  Sha256 sha;
  std::vector<char> buf(64 << 10);  // a small file's process does not fault in (and clear) 1 MiB
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f.get())) > 0) sha.add(buf.data(), n);
  if (std::ferror(f.get())) throw InputError(fmt::format("{}: cannot read to hash it", path));
  return sha.hex();
}

std::string sha256_of_text(const std::string& text) {
  Sha256 sha;
  sha.add(text.data(), text.size());
  return sha.hex();
}

}  // namespace shadecast
