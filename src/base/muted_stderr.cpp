// SPDX-License-Identifier: Apache-2.0
#include "base/muted_stderr.h"

#include <cstdio>

#include <fcntl.h>
#include <unistd.h>

namespace shadecast {

MutedStderr::MutedStderr() {
  std::fflush(stderr);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null < 0) return;  // nothing muted: the noise is shown, nothing is lost
  saved_ = ::fcntl(2, F_DUPFD_CLOEXEC, 3);
  if (saved_ >= 0 && ::dup2(null, 2) < 0) {
    ::close(saved_);
    saved_ = -1;
  }
  ::close(null);
}

std::string one_line(std::string e, const char* fallback) {
  while (!e.empty() && (e.back() == '\n' || e.back() == '\r')) e.pop_back();
  for (size_t at = e.find('\n'); at != std::string::npos; at = e.find('\n', at)) e.replace(at, 1, "; ");
  return e.empty() ? std::string(fallback) : e;
}

MutedStderr::~MutedStderr() {
  if (saved_ < 0) return;
  std::fflush(stderr);
  ::dup2(saved_, 2);
  ::close(saved_);
}

}  // namespace shadecast
