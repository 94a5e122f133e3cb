// SPDX-License-Identifier: Apache-2.0
#include "base/content_hash.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
// The SHA-256 functions themselves, not EVP: EVP's first digest initialises OpenSSL's
// providers and reads openssl.cnf, about 2 ms of a 64 x 36 render's 13 ms (issue 34
// item 5, bench/RESULTS.md). Deprecated in OpenSSL 3.0, still built and still on the
// CPU's SHA extensions.
#define OPENSSL_SUPPRESS_DEPRECATED
#include <openssl/sha.h>

#include "shadecast/base/error.h"

namespace shadecast {
namespace {

// OpenSSL's SHA-256 (it uses the CPU's SHA extensions where there are some: about
// 2 GB/s here, so hashing an OBJ costs a fraction of parsing it).
class Sha256 {
 public:
  Sha256() {
    if (SHA256_Init(&ctx_) != 1) throw std::runtime_error("SHA-256: OpenSSL could not start a digest");
  }
  void add(const void* data, size_t size) {
    if (SHA256_Update(&ctx_, data, size) != 1) throw std::runtime_error("SHA-256: OpenSSL digest failed");
  }
  std::string hex() {
    unsigned char digest[SHA256_DIGEST_LENGTH];
    if (SHA256_Final(digest, &ctx_) != 1) throw std::runtime_error("SHA-256: OpenSSL digest failed");
    std::string out;
    for (unsigned char byte : digest) out += fmt::format("{:02x}", byte);
    return out;
  }

 private:
  SHA256_CTX ctx_;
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
