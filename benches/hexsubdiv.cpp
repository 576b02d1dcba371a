// hexsubdiv: volumetric subdivision of a 20 x 20 x 20 hex block (hex_block)
// to level 3 (8000 -> 4,096,000 hexes), MLCS (tsr_hexmesh_subdivide, centroid
// smoothing by the dimension rule) beside plain multi-linear subdivision
// (the split alone, smooth = 0), timed in turn in one run on the same mesh, on
// 1 and 2 threads. The block has creases: a 60 degree feature angle makes its
// 12 box edges crease curves and its 8 corners fixed. No reference library
// subdivides hexahedral meshes (OpenSubdiv, CGAL and VTK do surfaces only),
// so the figure beside MLCS is the split it starts from: the ratio MLCS/split
// is the cost of the smoothing.
//
// Peak memory of one call: the process's VmHWM (/proc/self/status) after
// resetting it through /proc/self/clear_refs ("5", Linux 4.0+), minus VmRSS
// before the call; the output mesh is freed after each call.
//
//   hexsubdiv [--size N] [--levels L] [--runs N]
#include <tessera.h>

#include "bench_common.hpp"

#include <cstring>

namespace {

// A "VmXXX:  N kB" field of /proc/self/status in bytes (0 if absent).
size_t status_bytes(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const size_t n = std::strlen(field);
    while (std::getline(in, line)) {
        if (line.compare(0, n, field) == 0) {
            return static_cast<size_t>(std::strtoull(line.c_str() + n + 1, nullptr, 10)) * 1024;
        }
    }
    return 0;
}

// Resets VmHWM to the current RSS; false where the kernel does not allow it.
bool reset_peak() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
    out.flush();
    return static_cast<bool>(out);
}

tsr_hexmesh* subdivide(const tsr_hexmesh* mesh, uint32_t levels, bool smooth) {
    tsr_mlcs_options o = tsr_mlcs_options_default();
    o.feature_angle = 60.0;
    o.smooth = smooth ? 1u : 0u;
    tsr_hexmesh* out = nullptr;
    check(tsr_hexmesh_subdivide(mesh, levels, nullptr, &o, &out), "tsr_hexmesh_subdivide");
    return out;
}

// The extra memory one call holds at its peak, in MiB (negative: unknown).
double peak_mib(const tsr_hexmesh* mesh, uint32_t levels, bool smooth) {
    const size_t before = status_bytes("VmRSS:");
    if (!reset_peak()) {
        return -1.0;
    }
    tsr_hexmesh* out = subdivide(mesh, levels, smooth);
    const size_t peak = status_bytes("VmHWM:");
    tsr_hexmesh_free(out);
    return peak > before ? static_cast<double>(peak - before) / (1024.0 * 1024.0) : 0.0;
}

} // namespace

int main(int argc, char** argv) {
    size_t n = 20, levels = 3;
    int runs = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--size")) n = parse_size(argv[i + 1], "--size");
        else if (!std::strcmp(argv[i], "--levels")) levels = parse_size(argv[i + 1], "--levels");
        else if (!std::strcmp(argv[i], "--runs")) runs = static_cast<int>(parse_size(argv[i + 1], "--runs"));
        else {
            std::fprintf(stderr, "usage: hexsubdiv [--size N] [--levels L] [--runs N]\n");
            return 2;
        }
    }
    tsr_hexmesh* mesh = nullptr;
    check(tsr_hexmesh_block(n, n, n, 1.0, 1.0, 1.0, &mesh), "tsr_hexmesh_block");
    size_t in_hexes = 0;
    check(tsr_hexmesh_counts(mesh, nullptr, &in_hexes), "tsr_hexmesh_counts");
    const uint32_t l = static_cast<uint32_t>(levels);

    tsr_hexmesh* probe = subdivide(mesh, l, true);
    size_t out_vertices = 0, out_hexes = 0;
    double min_jac = 0.0;
    check(tsr_hexmesh_counts(probe, &out_vertices, &out_hexes), "tsr_hexmesh_counts");
    check(tsr_hexmesh_min_jacobian(probe, &min_jac), "tsr_hexmesh_min_jacobian");
    tsr_hexmesh_free(probe);

    std::printf("hexsubdiv: %zu^3 hex block (%zu hexes, feature angle 60 deg) to level %zu: %zu hexes, "
                "%zu vertices (MLCS min corner Jacobian %.3g); best of %d\n",
                n, in_hexes, levels, out_hexes, out_vertices, min_jac, runs);
    std::printf("CPU: %s; Tessera %s\n", cpu_model().c_str(), tsr_version_string());
    for (uint32_t threads : {1u, 2u}) {
        check(tsr_set_num_threads(threads), "tsr_set_num_threads");
        std::printf("%u thread(s); MLCS and split timed in turn\n", threads);
        Timed mlcs{"MLCS (split + smoothing)", [&] { tsr_hexmesh_free(subdivide(mesh, l, true)); }};
        Timed split{"multi-linear split only", [&] { tsr_hexmesh_free(subdivide(mesh, l, false)); }};
        best_of_alternating(runs, mlcs, split);
        const double pm = peak_mib(mesh, l, true), ps = peak_mib(mesh, l, false);
        std::printf("  MLCS  %.1f Mhexes/s, peak +%.0f MiB\n", out_hexes / mlcs.best * 1e-6, pm);
        std::printf("  split %.1f Mhexes/s, peak +%.0f MiB\n", out_hexes / split.best * 1e-6, ps);
        std::printf("  ratio MLCS/split time: %.2fx\n", mlcs.best / split.best);
    }
    tsr_hexmesh_free(mesh);
    return 0;
}
