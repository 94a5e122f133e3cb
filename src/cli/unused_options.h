// SPDX-License-Identifier: Apache-2.0
// Options that were given and that the render will not use, each said once, with why
// (issue 33: "what is ignored is said"): one table of (option, condition), read after
// the render job is loaded, when the frames' settings and the scene's maps are known.
#pragma once

#include <string>
#include <vector>

#include "cli/options.h"
#include "job/render_job.h"

namespace shadecast::cli {

// For each option of `c.given` that the job does not use: "--OPTION VALUE: why", in
// the table's order, each at most once.
std::vector<std::string> unused_options(const RenderCommand& c, const RenderJob& job);

}  // namespace shadecast::cli
