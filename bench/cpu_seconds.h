// Process CPU time for the bench programs.
#pragma once

#include <sys/resource.h>

namespace nearfar {

// CPU seconds of the whole process so far (all threads, user + system). On a shared machine this
// varies much less than wall time, because time spent descheduled does not count.
inline double cpu_seconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace nearfar
