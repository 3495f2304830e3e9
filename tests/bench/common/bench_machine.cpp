#include "bench_machine.hpp"

#include <fmt/format.h>
#include <sys/utsname.h>

#include <fstream>
#include <thread>

namespace ttool::bench {

std::string machine_description() {
  utsname u{};
  uname(&u);
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  // The load matters on a shared 2-core machine: timings taken under load are slower.
  std::string load = "unknown";
  std::ifstream loadavg("/proc/loadavg");
  double l1 = 0, l5 = 0, l15 = 0;
  if (loadavg >> l1 >> l5 >> l15) load = fmt::format("{:.2f} {:.2f} {:.2f}", l1, l5, l15);
  return fmt::format("{} {} {}; {}; {} cores; load {}", u.sysname, u.release, u.machine, cpu,
                     std::thread::hardware_concurrency(), load);
}

}  // namespace ttool::bench
