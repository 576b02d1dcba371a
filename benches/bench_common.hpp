// Helpers shared by the benchmark programs: status checks, the CPU model for
// the report, and command-line numbers.
#ifndef TESSERA_BENCH_COMMON_HPP
#define TESSERA_BENCH_COMMON_HPP

#include <tessera.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

// Exits with the status and message when a Tessera call fails.
inline void check(tsr_status s, const char* what) {
    if (s != TSR_OK) {
        std::fprintf(stderr, "%s failed: %s: %s\n", what, tsr_status_string(static_cast<uint32_t>(s)),
                     tsr_last_error_message());
        std::exit(1);
    }
}

// The "model name" line of /proc/cpuinfo.
inline std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) {
            const size_t colon = line.find(':');
            return colon == std::string::npos ? line : line.substr(colon + 2);
        }
    }
    return "unknown";
}

// A positive integer command-line value of `flag`, or exit(2).
inline size_t parse_size(const char* s, const char* flag) {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (end == s || *end != '\0' || v == 0) {
        std::fprintf(stderr, "%s needs a positive integer, got '%s'\n", flag, s);
        std::exit(2);
    }
    return static_cast<size_t>(v);
}

} // namespace

#endif
