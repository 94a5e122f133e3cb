// SPDX-License-Identifier: Apache-2.0
// Standard error pointed at /dev/null while a third-party decoder runs: libpng's
// default handlers print "libpng error: ..." to fd 2 even when OpenImageIO reports the
// same error through its own API, and OpenImageIO prints "OIIO DEBUG: ..." lines. The
// decoder's error is still reported, once, by the caller; what the user sees is that one
// message. Scoped: restored by the destructor, on every path out.
#pragma once

#include <string>

namespace shadecast {

// A decoder's message (OpenImageIO's geterror(), which joins what libpng or libjpeg said
// with newlines) on one line: its lines joined with "; ", the trailing newlines dropped,
// so that the one error naming the file is one line; empty: `fallback`.
std::string one_line(std::string message, const char* fallback);

class MutedStderr {
 public:
  MutedStderr();
  ~MutedStderr();
  MutedStderr(const MutedStderr&) = delete;
  MutedStderr& operator=(const MutedStderr&) = delete;

 private:
  int saved_ = -1;  // a duplicate of the original fd 2, or -1 where muting failed
};

}  // namespace shadecast
