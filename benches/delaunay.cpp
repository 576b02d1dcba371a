// delaunay: Delaunay tetrahedralization, Tessera (tsr_delaunay) against CGAL
// 5.5 (Delaunay_triangulation_3<Epick>, sequential and parallel with TBB) and
// TetGen 1.5 (tetrahedralize("Q")), on the same points in one run.
//
//   delaunay [--points N] [--grid N] [--runs N] [--seed N]
//
// Inputs: --points (default 1,000,000) uniform random points in [0,1]^3 and
// the --grid^3 (default 50^3 = 125,000) points of a grid, twice: in [0,1]^3
// (x = i/(N-1) rounded to double: nearly cospherical, so the predicates'
// floating-point filters fail and exact arithmetic decides) and with integer
// coordinates (exactly cospherical everywhere). Rows:
//   Tessera  tsr_delaunay, tsr_set_num_threads(1) and (2);
//   CGAL     the range constructor (insert of a range of (point, index)
//            pairs: spatial sort, then insertion), sequential; and parallel,
//            Triangulation_data_structure_3<..., Parallel_tag> with a
//            Lock_data_structure grid of 50^3 cells over the points' bounding
//            box (as CGAL's parallel_insertion_in_delaunay_3 example), TBB
//            limited to 2 threads by tbb::global_control (built only when TBB
//            and CGAL_TBB_support are found);
//   TetGen   tetrahedralize("Q") from a tetgenio with firstnumber 0.
// Each input is prepared in the library's own form (Tessera's xyz array,
// CGAL's vector of (Point_3, index), TetGen's pointlist) before the clock
// starts; the clock covers the construction only. Best of --runs (default 3).
//
// Every run is a fork()ed child of a parent that only holds the points (it
// starts no thread: neither Tessera's pool nor TBB, so the children can), so
// no run sees memory that another freed, and peaks cannot mask each other.
// Memory: the child resets VmHWM to its current RSS (/proc/self/clear_refs
// "5"), reads VmRSS, builds, and reports VmHWM - that RSS (peak) and VmRSS -
// that RSS (retained, the result), as bytes per input point. glibc's mmap
// threshold is fixed at 128 KiB (mallopt) so large blocks are fresh mappings
// returned on free (else the dynamic threshold would change between the
// libraries' allocation patterns). Tessera's Rust code allocates through the
// same glibc malloc; TBB's scalable allocator maps its own memory (counted in
// RSS all the same).
//
// Before the table is printed, the results are compared: on the random input
// every row's tet set (count and an order-independent hash of the sorted
// 4-index tets) must be the same (the Delaunay tetrahedralization is unique
// in general position); Tessera's must not depend on its thread count. On the
// grid the tetrahedralization is not unique: counts must agree, the tet sets
// are reported.
//
// CGAL and TetGen are included before tessera.h, CGAL before TetGen (whose
// header defines the macro REAL).
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/version.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#include <tbb/version.h>
#endif

#define TETLIBRARY
#include <tetgen.h>

#include <tessera.h>

#include "bench_common.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
using Cb = CGAL::Delaunay_triangulation_cell_base_3<K>;
using Dt = CGAL::Delaunay_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb, Cb>>;
#ifdef CGAL_LINKED_WITH_TBB
using DtPar = CGAL::Delaunay_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>>;
#endif

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// VmRSS and VmHWM of this process, KiB.
struct Mem {
    long rss = 0, hwm = 0;
};
Mem mem() {
    std::ifstream in("/proc/self/status");
    std::string line;
    Mem m;
    while (std::getline(in, line)) {
        if (line.rfind("VmRSS:", 0) == 0) m.rss = std::stol(line.substr(6));
        if (line.rfind("VmHWM:", 0) == 0) m.hwm = std::stol(line.substr(6));
    }
    return m;
}

// Order-independent hash of a tet set: the sum of a mix of each tet's
// sorted indices.
uint64_t mix(uint64_t x) { // splitmix64's finaliser
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}
uint64_t tet_hash(std::array<uint32_t, 4> t) {
    std::sort(t.begin(), t.end());
    return mix(mix((uint64_t(t[0]) << 32 | t[1]) + 0x9e3779b97f4a7c15ULL) ^ (uint64_t(t[2]) << 32 | t[3]));
}

// What a child reports through its pipe.
struct Result {
    double seconds = 0.0;
    long peak_kib = 0, retained_kib = 0;
    uint64_t tets = 0, hash = 0;
    int ok = 0;
};

// Timing and memory around `build`, then `hash` (untimed) when asked.
template <class Build, class Hash> Result measure(Build&& build, Hash&& hash, bool with_hash) {
    Result r;
    std::ofstream("/proc/self/clear_refs") << "5"; // VmHWM := VmRSS
    const Mem m0 = mem();
    const double t0 = now_s();
    auto made = build();
    r.seconds = now_s() - t0;
    const Mem m1 = mem();
    r.peak_kib = std::max(m1.hwm, m1.rss) - m0.rss;
    r.retained_kib = m1.rss - m0.rss;
    if (with_hash) hash(made, r);
    r.ok = 1;
    return r;
}

enum class Method { Tessera, CgalSeq, CgalPar, TetGen };

// One run, in this (child) process.
Result run_here(Method m, int threads, const std::vector<double>& xyz, bool with_hash) {
    const size_t n = xyz.size() / 3;
    if (m == Method::Tessera) {
        check(tsr_set_num_threads(static_cast<uint32_t>(threads)), "tsr_set_num_threads");
        return measure(
            [&] {
                tsr_tetmesh* mesh = nullptr;
                check(tsr_delaunay(xyz.data(), n, &mesh), "tsr_delaunay");
                return mesh;
            },
            [&](tsr_tetmesh* mesh, Result& r) {
                size_t nt = 0;
                const uint32_t* t = nullptr;
                check(tsr_tetmesh_counts(mesh, nullptr, &nt, nullptr), "tsr_tetmesh_counts");
                check(tsr_tetmesh_arrays(mesh, nullptr, &t, nullptr), "tsr_tetmesh_arrays");
                r.tets = nt;
                for (size_t i = 0; i < nt; ++i) {
                    r.hash += tet_hash({t[4 * i], t[4 * i + 1], t[4 * i + 2], t[4 * i + 3]});
                }
            },
            with_hash);
    }
    if (m == Method::TetGen) {
        auto in = std::make_unique<tetgenio>(); // owns pointlist (delete[] in its destructor)
        in->firstnumber = 0;
        in->numberofpoints = static_cast<int>(n);
        in->pointlist = new REAL[xyz.size()];
        std::copy(xyz.begin(), xyz.end(), in->pointlist);
        return measure(
            [&] {
                auto out = std::make_unique<tetgenio>();
                tetrahedralize(const_cast<char*>("Q"), in.get(), out.get());
                return out;
            },
            [&](const std::unique_ptr<tetgenio>& out, Result& r) {
                const int* t = out->tetrahedronlist;
                r.tets = static_cast<uint64_t>(out->numberoftetrahedra);
                for (size_t i = 0; i < r.tets; ++i) {
                    r.hash += tet_hash({uint32_t(t[4 * i]), uint32_t(t[4 * i + 1]), uint32_t(t[4 * i + 2]),
                                        uint32_t(t[4 * i + 3])});
                }
            },
            with_hash);
    }
    std::vector<std::pair<P, uint32_t>> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = {P(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]), static_cast<uint32_t>(i)};
    auto hash = [](const auto& dt, Result& r) {
        for (auto c : dt->finite_cell_handles()) {
            ++r.tets;
            r.hash +=
                tet_hash({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
        }
    };
    if (m == Method::CgalSeq) {
        return measure([&] { return std::make_unique<Dt>(v.begin(), v.end()); }, hash, with_hash);
    }
#ifdef CGAL_LINKED_WITH_TBB
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    CGAL::Bbox_3 box;
    for (const auto& p : v) box += p.first.bbox();
    return measure(
        [&] {
            auto lock = std::make_unique<DtPar::Lock_data_structure>(box, 50);
            auto dt = std::make_unique<DtPar>(v.begin(), v.end(), lock.get());
            return std::make_pair(std::move(lock), std::move(dt));
        },
        [&](const auto& made, Result& r) { hash(made.second, r); }, with_hash);
#else
    std::fprintf(stderr, "CGAL's parallel triangulation needs TBB\n");
    std::exit(1);
#endif
}

// One run in a fork()ed child.
Result run_child(Method m, int threads, const std::vector<double>& xyz, bool with_hash) {
    std::fflush(stdout);
    int fd[2];
    if (pipe(fd) != 0) {
        std::perror("pipe");
        std::exit(1);
    }
    const pid_t pid = fork();
    if (pid < 0) {
        std::perror("fork");
        std::exit(1);
    }
    if (pid == 0) {
        close(fd[0]);
        const Result r = run_here(m, threads, xyz, with_hash);
        const bool sent = write(fd[1], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
        std::fflush(stdout);
        _exit(sent ? 0 : 1);
    }
    close(fd[1]);
    Result r;
    const bool got = read(fd[0], &r, sizeof r) == static_cast<ssize_t>(sizeof r);
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) r.ok = 0;
    return r;
}

struct Row {
    const char* name;
    Method method;
    int threads;
};

bool ok = true;
void require(bool cond, const char* what) {
    std::printf("  [%s] %s\n", cond ? "ok" : "FAIL", what);
    ok = ok && cond;
}

std::vector<std::string> table;

void bench(const std::string& input, const std::vector<double>& xyz, bool unique, int runs) {
    const size_t n = xyz.size() / 3;
    std::printf("\n%s (%zu points)\n", input.c_str(), n);
    std::vector<Row> rows = {{"Tessera tsr_delaunay", Method::Tessera, 1},
                             {"Tessera tsr_delaunay", Method::Tessera, 2},
                             {"CGAL Delaunay_triangulation_3", Method::CgalSeq, 1}};
#ifdef CGAL_LINKED_WITH_TBB
    rows.push_back({"CGAL Delaunay_triangulation_3, Parallel_tag", Method::CgalPar, 2});
#else
    std::printf("  (CGAL's parallel row skipped: built without TBB / CGAL_TBB_support)\n");
#endif
    rows.push_back({"TetGen tetrahedralize(\"Q\")", Method::TetGen, 1});
    std::vector<Result> best(rows.size());
    for (size_t i = 0; i < rows.size(); ++i) {
        std::printf("  %-44s %d thr:", rows[i].name, rows[i].threads);
        for (int r = 0; r < runs; ++r) {
            const Result res = run_child(rows[i].method, rows[i].threads, xyz, r == 0);
            if (!res.ok) {
                std::printf(" run failed\n");
                ok = false;
                return;
            }
            std::printf(" %.3f s", res.seconds);
            std::fflush(stdout);
            if (r == 0) {
                best[i] = res;
            } else {
                best[i].seconds = std::min(best[i].seconds, res.seconds);
                best[i].peak_kib = std::max(best[i].peak_kib, res.peak_kib);
            }
        }
        std::printf("   (%llu tets, hash %016llx)\n", static_cast<unsigned long long>(best[i].tets),
                    static_cast<unsigned long long>(best[i].hash));
    }
    bool same_count = true, same_set = true;
    for (const Result& r : best) {
        same_count = same_count && r.tets == best[0].tets;
        same_set = same_set && r.tets == best[0].tets && r.hash == best[0].hash;
    }
    require(best[1].tets == best[0].tets && best[1].hash == best[0].hash,
            "Tessera: the same tets with 1 and 2 threads");
    if (unique) {
        require(same_set, "every row has the same tet set (count and hash): the unique Delaunay tetrahedralization");
    } else {
        require(same_count, "every row has the same tet count (degenerate input: the tet sets may differ)");
        for (size_t i = 2; i < rows.size(); ++i) {
            std::printf("  %s: tet set %s Tessera's\n", rows[i].name,
                        best[i].hash == best[0].hash ? "equal to" : "differs from");
        }
    }
    for (size_t i = 0; i < rows.size(); ++i) {
        const Result& r = best[i];
        const double tsr = best[rows[i].threads == 2 ? 1 : 0].seconds; // Tessera with the same thread count
        char ratio[32] = "";
        if (rows[i].method != Method::Tessera) std::snprintf(ratio, sizeof ratio, "%.2fx", r.seconds / tsr);
        char buf[256];
        std::snprintf(buf, sizeof buf, "| %-24s | %-44s | %7d | %9.3f | %11s | %10.0f | %10.0f |", input.c_str(),
                      rows[i].name, rows[i].threads, r.seconds, ratio, 1024.0 * r.peak_kib / n,
                      1024.0 * r.retained_kib / n);
        table.emplace_back(buf);
    }
}

} // namespace

int main(int argc, char** argv) {
    size_t points = 1000000, grid = 50, seed = 20260614;
    int runs = 3;
    mallopt(M_MMAP_THRESHOLD, 128 * 1024); // see the top
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--points" || a == "--grid" || a == "--runs" || a == "--seed") && i + 1 < argc) {
            const size_t v = parse_size(argv[++i], a.c_str());
            if (a == "--points") points = std::max<size_t>(v, 4);
            if (a == "--grid") grid = std::max<size_t>(v, 2);
            if (a == "--runs") runs = static_cast<int>(v);
            if (a == "--seed") seed = v;
        } else {
            std::fprintf(stderr, "usage: %s [--points N] [--grid N] [--runs N] [--seed N]\n", argv[0]);
            return 2;
        }
    }
    std::printf("machine: %ld online CPUs (nproc), hardware_concurrency %u, CPU: %s\n",
                sysconf(_SC_NPROCESSORS_ONLN), std::thread::hardware_concurrency(), cpu_model().c_str());
#ifdef CGAL_LINKED_WITH_TBB
    const std::string tbb = std::string("TBB ") + TBB_VERSION_STRING;
#else
    const std::string tbb = "no TBB";
#endif
    std::printf("Tessera %s; CGAL %s (Epick, %s); TetGen 1.5; best of %d runs, each in a fresh fork()ed child; "
                "seed %zu\n",
                tsr_version_string(), CGAL_VERSION_STR, tbb.c_str(), runs, seed);

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> xyz(3 * points);
    for (double& x : xyz) x = unit(rng);
    bench(std::to_string(points) + " random", xyz, true, runs);

    // The grid in [0,1]^3 (x = i/(N-1), rounded) and with integer coordinates.
    for (const double h : {1.0 / static_cast<double>(grid - 1), 0.0}) {
        xyz.clear();
        auto c = [&](size_t i) { return h > 0.0 ? static_cast<double>(i) / static_cast<double>(grid - 1) : double(i); };
        for (size_t k = 0; k < grid; ++k)
            for (size_t j = 0; j < grid; ++j)
                for (size_t i = 0; i < grid; ++i) xyz.insert(xyz.end(), {c(i), c(j), c(k)});
        bench(std::to_string(grid) + "^3 grid" + (h > 0.0 ? " in [0,1]" : ", integer"), xyz, false, runs);
    }

    std::printf("\n| %-24s | %-44s | threads | seconds   | ref/Tessera | peak B/pt  | kept B/pt  |\n", "input",
                "method");
    std::printf("|:%s|:%s|--------:|----------:|------------:|-----------:|-----------:|\n",
                std::string(25, '-').c_str(), std::string(45, '-').c_str());
    for (const std::string& r : table) std::printf("%s\n", r.c_str());
    std::printf("(ref/Tessera: the reference's seconds over Tessera's with the same thread count; peak: VmHWM "
                "growth, kept: VmRSS growth after construction, bytes per input point)\n");
    if (!ok) {
        std::fprintf(stderr, "\ndelaunay: the results do not agree or a run failed; the timings are not comparable\n");
        return 1;
    }
    return 0;
}
