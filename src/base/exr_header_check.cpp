// SPDX-License-Identifier: Apache-2.0
// The header's layout, from "OpenEXR File Layout" (F. Kainz, ILM; openexr.com, "Technical
// Information: OpenEXR File Layout"): the magic number 20000630 and the version field
// (4 bytes each, little-endian: the version in the low 8 bits, bit 12 "multi-part"),
// then a header: attributes, each a null-terminated name (at most 31 bytes, 255 with
// the "long names" bit 10; 255 is allowed for both), a null-terminated type name, an
// int32 size and that many bytes of value, until a null byte (an empty name). A
// multi-part file holds one header per part and ends the list with one more null byte
// (an empty header). The offset tables and pixels follow; OpenEXR checks those.
#include "base/exr_header_check.h"

#include <array>
#include <cstdint>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

namespace shadecast {
namespace {

constexpr uint32_t exr_magic = 20000630;
constexpr uint32_t version_bits = 0xff, multipart_flag = 1u << 12;
constexpr size_t max_name = 255;  // OpenEXR's Name::SIZE less its null

// A file read forwards through a small buffer; values are skipped, never read.
class HeaderBytes {
 public:
  HeaderBytes(int fd, uint64_t size) : fd_(fd), size_(size) {}
  uint64_t pos() const { return pos_; }
  uint64_t left() const { return size_ - pos_; }
  bool byte(char& c) {
    if (pos_ >= size_) return false;
    if (pos_ < start_ || pos_ >= start_ + got_) fill();
    if (pos_ >= start_ + got_) return false;
    c = buf_[size_t(pos_ - start_)];
    ++pos_;
    return true;
  }
  bool int32(int64_t& v) {
    uint32_t u = 0;
    for (int b = 0; b < 4; ++b) {
      char c;
      if (!byte(c)) return false;
      u |= uint32_t(static_cast<unsigned char>(c)) << (8 * b);
    }
    v = int32_t(u);
    return true;
  }
  void skip(uint64_t n) { pos_ += n; }  // n <= left(), checked by the caller

 private:
  void fill() {
    start_ = pos_;
    const ssize_t n = ::pread(fd_, buf_.data(), buf_.size(), off_t(pos_));
    got_ = n > 0 ? uint64_t(n) : 0;
  }
  int fd_;
  uint64_t size_, pos_ = 0, start_ = 0, got_ = 0;
  std::array<char, 4096> buf_{};
};

// A name from the file, for a one-line message: printable ASCII kept, the rest '?'.
std::string printable(const std::string& s) {
  std::string out = s.substr(0, 64);
  for (char& c : out)
    if (c < 0x20 || c > 0x7e) c = '?';
  return out;
}

enum class Text { whole, end, too_long };
// A null-terminated name of at most `max` bytes before the null.
Text read_text(HeaderBytes& in, size_t max, std::string& out) {
  out.clear();
  for (char c; in.byte(c);) {
    if (c == '\0') return Text::whole;
    if (out.size() == max) return Text::too_long;
    out += c;
  }
  return Text::end;
}

// One header's attributes up to its empty name; `count` is how many it held.
std::string walk_header(HeaderBytes& in, const std::string& part, int& count) {
  const auto off_end = [&](const std::string& where) {
    return fmt::format("its OpenEXR header{} runs off the end of the file ({} bytes) in {}", part,
                       in.pos(), where);
  };
  for (count = 0;; ++count) {
    std::string name, type;
    const Text n = read_text(in, max_name, name);
    if (n == Text::end) return off_end(fmt::format("the name of attribute {}", count + 1));
    if (n == Text::too_long)
      return fmt::format("its OpenEXR header{} names attribute {} \"{}...\" with more than {} bytes", part,
                         count + 1, printable(name), max_name);
    if (name.empty()) return {};
    const std::string what = fmt::format("attribute \"{}\"", printable(name));
    const Text t = read_text(in, max_name, type);
    if (t == Text::end) return off_end(what + "'s type");
    if (t == Text::too_long)
      return fmt::format("its OpenEXR header{}'s {} has a type name of more than {} bytes", part, what, max_name);
    int64_t size = 0;
    if (!in.int32(size)) return off_end(what + "'s size");
    if (size < 0 || uint64_t(size) > in.left())
      return fmt::format("its OpenEXR header{}'s {} ({}) declares {} bytes, but only {} bytes are left in the file",
                         part, what, printable(type), size, in.left());
    in.skip(uint64_t(size));
  }
}

}  // namespace

std::string exr_header_refusal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) return {};
  struct stat st {};
  std::string why;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    HeaderBytes in(fd, uint64_t(st.st_size));
    int64_t magic = 0, version = 0;
    if (in.int32(magic) && uint32_t(magic) == exr_magic) {
      if (!in.int32(version)) {
        why = "its OpenEXR version field runs off the end of the file";
      } else if ((uint32_t(version) & version_bits) != 2) {
        why = fmt::format("OpenEXR file version {}; OpenEXR reads version 2", uint32_t(version) & version_bits);
      } else {
        const bool multipart = uint32_t(version) & multipart_flag;
        // A multi-part file's list of headers ends with an empty one.
        for (int p = 1, count = 1; why.empty() && count > 0 && (p == 1 || multipart); ++p)
          why = walk_header(in, multipart ? fmt::format(" (part {})", p) : "", count);
      }
    }
  }
  ::close(fd);
  return why;
}

}  // namespace shadecast
