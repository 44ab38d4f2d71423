#pragma once
#include <string>

namespace clampsim::cli {

// `clampsim bench [NAME]`: without a name lists the benchmarks. Each prints a table and ends
// with its headline figures as `key: value` lines. Returns the process exit code.
int RunBenchmark(const std::string& name);

// `clampsim bench obb` (bench_obb.cpp): SAT OBB distance vs FCL's box-box distance.
int RunObbBenchmark();

// `clampsim bench obbtree` (bench_obbtree.cpp): OBB-tree build from scratch and cache load.
int RunObbTreeBenchmark();

// `clampsim bench integrators` (bench_integrators.cpp): integrator choices for stiff contact.
int RunIntegratorBenchmark();

}  // namespace clampsim::cli
