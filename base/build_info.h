#pragma once
// What made this binary and what it runs on. Floating-point results depend on both (the
// compiler's flags decide fused multiply-adds and vector widths; the CPU decides which libm
// variants run), so every run record carries them and a sweep that mixed them can say so.

#include <string>
#include <vector>

namespace ltldmp::base {

struct BuildInfo {
  std::string version;  // the project's version, e.g. "0.1.0"
  // `git describe`-style commit of the source tree: 12 hex digits, "+dirty" when tracked files
  // differed from it at build time, or "unknown" outside a git checkout.
  std::string commit;
  // Compiler, build type and the flags that decide numbers, e.g.
  // "GNU 12.2.0 Release -O3 -DNDEBUG -march=x86-64-v3".
  std::string flags;
};

// The build this binary comes from (fixed at build time).
const BuildInfo& ThisBuild();

// The processor's model name as the kernel reports it ("model name" in /proc/cpuinfo), or
// "unknown" where the kernel does not say.
const std::string& CpuModel();

// The instruction-set extensions of the build's CPU baseline (LTLDMP_ARCH) that the running CPU
// lacks, e.g. {"avx2", "fma"}; empty when it has them all, and for builds without a stated
// baseline. Checked before main: a binary started on an older node prints
// CpuBaselineMessage and exits 1, instead of crashing on an illegal instruction mid-sweep.
std::vector<std::string> MissingCpuFeatures();
std::string CpuBaselineMessage(const std::vector<std::string>& missing);

}  // namespace ltldmp::base
