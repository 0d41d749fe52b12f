#include "base/build_info.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "base/build_commit.h"  // generated at every build: LTLDMP_BUILD_COMMIT
#include "base/build_flags.h"   // generated at configure time: LTLDMP_BUILD_FLAGS, LTLDMP_VERSION
#include "base/parse_number.h"

namespace ltldmp::base {
namespace {

std::string ReadCpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    if (TrimBlanks(line.substr(0, colon)) != "model name") continue;
    const std::string model(TrimBlanks(line.substr(colon + 1)));
    if (!model.empty()) return model;
  }
  return "unknown";
}

// Runs before every dynamic initialiser of the program (priority 101 < the default 65535), so
// before any code compiled for the baseline. This file itself is compiled for plain x86-64.
__attribute__((constructor(101))) void RefuseACpuBelowTheBaseline() {
  const std::vector<std::string> missing = MissingCpuFeatures();
  if (missing.empty()) return;
  std::fputs(CpuBaselineMessage(missing).c_str(), stderr);
  std::_Exit(EXIT_FAILURE);  // no destructors: nothing was constructed yet
}

}  // namespace

std::vector<std::string> MissingCpuFeatures() {
  std::vector<std::string> missing;
#if defined(LTLDMP_CPU_LEVEL) && (defined(__x86_64__) || defined(__i386__))
  __builtin_cpu_init();
  // __builtin_cpu_supports takes string literals only, hence one line per feature. The lists
  // are the features of x86-64-v2 and -v3 that both GCC and clang can query.
#define LTLDMP_REQUIRE_CPU(feature) \
  if (!__builtin_cpu_supports(feature)) missing.push_back(feature)
#if LTLDMP_CPU_LEVEL >= 2
  LTLDMP_REQUIRE_CPU("ssse3");
  LTLDMP_REQUIRE_CPU("sse4.1");
  LTLDMP_REQUIRE_CPU("sse4.2");
  LTLDMP_REQUIRE_CPU("popcnt");
#endif
#if LTLDMP_CPU_LEVEL >= 3
  LTLDMP_REQUIRE_CPU("avx");
  LTLDMP_REQUIRE_CPU("avx2");
  LTLDMP_REQUIRE_CPU("fma");
  LTLDMP_REQUIRE_CPU("bmi");
  LTLDMP_REQUIRE_CPU("bmi2");
#endif
#undef LTLDMP_REQUIRE_CPU
#endif
  return missing;
}

std::string CpuBaselineMessage(const std::vector<std::string>& missing) {
  std::string list;
  for (const std::string& feature : missing) list += (list.empty() ? "" : ", ") + feature;
  return "error: this ltldmp was built for a CPU with " + list + " (build `" + ThisBuild().flags +
         "`), which this CPU (" + CpuModel() +
         ") lacks; build it on this machine with -DLTLDMP_ARCH=x86-64-v2 or native\n";
}

const BuildInfo& ThisBuild() {
  static const BuildInfo build{LTLDMP_VERSION, LTLDMP_BUILD_COMMIT, LTLDMP_BUILD_FLAGS};
  return build;
}

const std::string& CpuModel() {
  static const std::string model = ReadCpuModel();
  return model;
}

}  // namespace ltldmp::base
