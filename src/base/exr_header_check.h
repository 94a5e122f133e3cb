// SPDX-License-Identifier: Apache-2.0
// An OpenEXR file's header walked before OpenEXR or OpenImageIO reads it. OpenEXR
// trusts each attribute's declared size and allocates it before it reads the value: a
// 455-byte map whose `capDate` string claims 1,105,330,195 bytes cost 7.6 s and 1.2 GB
// inside its header read before it was refused (issue 33, family 1: every image is
// sized before it is decoded). This walk reads only the names, types and sizes and
// skips each value, so it costs a few reads whatever the header claims.
#pragma once

#include <string>

namespace shadecast {

// Empty when the file at `path` is not an OpenEXR file (it does not start with the
// magic number, or cannot be opened, or is not a regular file: another check's
// business) or when its header, every part's for a multi-part file, lies inside the
// file. Otherwise the reason, on one line, naming the attribute: one whose declared
// size is negative or exceeds the bytes left in the file, a header that runs off the
// file's end, a name or type longer than OpenEXR allows, or a version other than 2.
// The caller names the file.
std::string exr_header_refusal(const std::string& path);

}  // namespace shadecast
