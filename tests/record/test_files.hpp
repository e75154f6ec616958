// Scratch files for the record tests (the truncation tests rewrite a file thousands of times,
// so tmpfs matters here): the shared per-process scratch folder.
#pragma once

#include "scratch.hpp"

namespace rtest {

using tether_test::scratch_dir;
using tether_test::slurp;
using tether_test::spit;

inline std::string temp_path(const std::string& name) { return tether_test::scratch_path(name); }

}  // namespace rtest
