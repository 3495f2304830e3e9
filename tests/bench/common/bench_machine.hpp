#pragma once
// The machine line every benchmark prints first, so its figures can be compared across machines.
#include <string>

namespace ttool::bench {

// "Linux 6.1 ... x86_64; <CPU model>; 2 cores; load 1.2 1.5 1.8"
std::string machine_description();

}  // namespace ttool::bench
