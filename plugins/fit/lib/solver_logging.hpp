// Ceres logs through glog to stderr ("W1216 12:00:00.000 line_search.cc:...] Line search
// failed ..."): lines users cannot act on, mixed into the fit commands' own messages. The fits
// report what went wrong themselves, so glog is silenced below FATAL before a solver runs.
#pragma once

#include <glog/logging.h>

namespace tether::fit {

inline void quiet_solver_logging() { FLAGS_minloglevel = google::GLOG_FATAL; }

}  // namespace tether::fit
