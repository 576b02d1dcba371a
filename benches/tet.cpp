// tet: tetrahedral meshes, Tessera (tsr_tetmesh_*) against VTK 9.1 and CGAL
// 5.5 on the same tets in one run, with 1 and 2 threads where the library
// offers threads (Tessera: tsr_set_num_threads; VTK: vtkSMPTools::Initialize
// and vtkSMPTools::For; CGAL's locate is serial).
//
//   tet [--grid N] [--sites N] [--points N] [--runs N] [--seed N]
//
// (i)   Half-face linking: the N^3-vertex grid (default 100^3) split into
//       6 Kuhn tets per cube, positively oriented (5,821,794 tets):
//       tsr_tetmesh_create (copy, exact orientation check, linking) against
//       vtkUnstructuredGrid::BuildLinks + GetCellNeighbors on the 4 faces of
//       every tet. The vtkUnstructuredGrid is built outside the timing.
// (ii)  Random-order location: the finite cells of CGAL's 3D Delaunay
//       triangulation of --sites random points in [0,1]^3 (default 200,000:
//       ~1.3M tets), the same tets in Tessera and in a vtkUnstructuredGrid;
//       --points (default 1,000,000) uniform random points in [0,1]^3:
//       tsr_tetmesh_locate against vtkStaticCellLocator::FindCell (and CGAL's
//       locate without hint). Tessera builds its location index on the first
//       call (timed on 1 point); VTK's BuildLocator is timed separately.
// (iii) Coherent location: the same points in CGAL's Hilbert order:
//       tsr_tetmesh_locate against Delaunay_triangulation_3::locate(p, hint)
//       with the previous cell as hint (and FindCell).
// (iv)  Memory: VmRSS growth (retained) and VmHWM growth (peak; reset through
//       /proc/self/clear_refs) of Tessera's mesh and of its location index per
//       million tets, and VTK's grid, links and locator. glibc's mmap threshold
//       is fixed at 128 KiB (mallopt) for the whole run, so every large block
//       is a fresh mapping returned on free: without it, blocks freed by
//       earlier runs are reused and the RSS growth understates the memory.
//       Both libraries allocate through the same malloc, so timings see the
//       same (first-use) page faults.
// Results are compared before timings are printed: VTK's neighbours must
// equal Tessera's opposite[]; located tets must agree, except where VTK's
// vtkTetra accepts a point up to 1e-3 (parametric) outside the tet it returns
// or the point lies on a shared face (checked: Tessera's tet contains the
// point by its own weights), and CGAL's must agree except where CGAL reports
// a facet/edge/vertex.
//
// CGAL is included before tessera.h: tessera.h defines un-prefixed macros
// (BOUNDARY, OUTSIDE, ...) that would rewrite CGAL identifiers.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/version.h>

#include <tessera.h>

#include "bench_common.hpp"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSMPThreadLocalObject.h>
#include <vtkSMPTools.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVersion.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <malloc.h>
#include <unistd.h>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<uint32_t, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Dt = CGAL::Delaunay_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb, Cb>>;

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// VmRSS and VmHWM of this process, MiB.
struct Mem {
    double rss = 0.0, hwm = 0.0;
};
Mem mem() {
    std::ifstream in("/proc/self/status");
    std::string line;
    Mem m;
    while (std::getline(in, line)) {
        if (line.rfind("VmRSS:", 0) == 0) m.rss = std::stod(line.substr(6)) / 1024.0;
        if (line.rfind("VmHWM:", 0) == 0) m.hwm = std::stod(line.substr(6)) / 1024.0;
    }
    return m;
}
// Resets VmHWM to the current RSS (Linux >= 4.0); false where not allowed.
bool reset_peak() {
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
    f.flush();
    return static_cast<bool>(f);
}

void vtk_threads(int n) {
    vtkSMPTools::Initialize(n);
    std::printf("  (vtkSMPTools::Initialize(%d): GetEstimatedNumberOfThreads() = %d)\n", n,
                vtkSMPTools::GetEstimatedNumberOfThreads());
}

// A vtkUnstructuredGrid of VTK_TETRA from Tessera-layout arrays.
vtkNew<vtkUnstructuredGrid> make_ugrid(const std::vector<double>& pts, const std::vector<uint32_t>& tets) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(static_cast<vtkIdType>(pts.size() / 3));
    std::copy(pts.begin(), pts.end(), static_cast<double*>(points->GetVoidPointer(0)));
    vtkNew<vtkIdTypeArray> conn;
    conn->SetNumberOfValues(static_cast<vtkIdType>(tets.size()));
    for (size_t i = 0; i < tets.size(); ++i) conn->SetValue(static_cast<vtkIdType>(i), tets[i]);
    vtkNew<vtkCellArray> cells;
    cells->SetData(4, conn);
    vtkNew<vtkUnstructuredGrid> ug;
    ug->SetPoints(points);
    ug->SetCells(VTK_TETRA, cells);
    return ug;
}

tsr_tetmesh* create(const std::vector<double>& pts, const std::vector<uint32_t>& tets, uint32_t fix) {
    tsr_tetmesh_options o = tsr_tetmesh_options_default();
    o.fix_orientation = fix;
    tsr_tetmesh* m = nullptr;
    check(tsr_tetmesh_create(pts.data(), pts.size() / 3, tets.data(), tets.size() / 4, &o, &m), "tsr_tetmesh_create");
    return m;
}

bool ok = true;
void require(bool cond, const char* what) {
    std::printf("  [%s] %s\n", cond ? "ok" : "FAIL", what);
    ok = ok && cond;
}

// Tessera's half-face face vertices (face f is opposite local vertex f).
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {1, 0, 2}};

struct Table {
    std::vector<std::string> rows;
    void add(const char* what, int threads, double tsr, double ref) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "| %-46s | %7d | %9.4f | %11.4f | %10.2fx |", what, threads, tsr, ref,
                      ref / tsr);
        rows.emplace_back(buf);
    }
};

// (i) Kuhn grid: linking.
void linking(size_t n, int runs, Table& table) {
    std::printf("\n(i) half-face linking: %zu^3-vertex grid, 6 Kuhn tets per cube\n", n);
    const double h = 1.0 / static_cast<double>(n - 1);
    std::vector<double> pts;
    pts.reserve(3 * n * n * n);
    for (size_t k = 0; k < n; ++k)
        for (size_t j = 0; j < n; ++j)
            for (size_t i = 0; i < n; ++i) {
                pts.push_back(h * static_cast<double>(i));
                pts.push_back(h * static_cast<double>(j));
                pts.push_back(h * static_cast<double>(k));
            }
    // Path 0 -> e_a -> e_a + e_b -> (1,1,1) for the 6 axis orders (a, b, c);
    // odd permutations are negative, so their last two vertices are swapped.
    const int perms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    std::vector<uint32_t> tets;
    tets.reserve(24 * (n - 1) * (n - 1) * (n - 1));
    for (size_t k = 0; k + 1 < n; ++k)
        for (size_t j = 0; j + 1 < n; ++j)
            for (size_t i = 0; i + 1 < n; ++i) {
                auto v = [&](int b) {
                    return static_cast<uint32_t>((i + (b & 1)) + n * ((j + ((b >> 1) & 1)) + n * (k + (b >> 2))));
                };
                for (int p = 0; p < 6; ++p) {
                    const int b1 = 1 << perms[p][0], b2 = b1 | (1 << perms[p][1]);
                    if (p < 3) {
                        tets.insert(tets.end(), {v(0), v(b1), v(b2), v(7)});
                    } else {
                        tets.insert(tets.end(), {v(0), v(b1), v(7), v(b2)});
                    }
                }
            }
    const size_t nt = tets.size() / 4;
    std::printf("  %zu vertices, %zu tets, %zu half-faces\n", pts.size() / 3, nt, 4 * nt);

    // (iv) Tessera's mesh memory, measured on the first creation (2 threads).
    check(tsr_set_num_threads(2), "tsr_set_num_threads(2)");
    const bool peak_ok = reset_peak();
    const Mem m0 = mem();
    tsr_tetmesh* mesh = create(pts, tets, 0);
    const Mem m1 = mem();
    size_t flipped = 1;
    check(tsr_tetmesh_counts(mesh, nullptr, nullptr, &flipped), "tsr_tetmesh_counts");
    require(flipped == 0, "every Kuhn tet is positively oriented (tsr_tetmesh_create without fix_orientation)");
    reset_peak();
    const Mem m2a = mem();
    uint32_t t = 0;
    const double centre[3] = {0.5, 0.5, 0.5};
    check(tsr_tetmesh_locate(mesh, centre, 1, &t), "tsr_tetmesh_locate");
    const Mem m2 = mem();
    const double mt = static_cast<double>(nt) / 1e6;
    std::printf("  memory (Tessera, %s): mesh retained %.1f MiB (%.1f MiB per M tets), peak during create +%.1f MiB "
                "(%.1f per M tets); location index retained %.1f MiB (%.1f per M tets), peak +%.1f MiB\n",
                peak_ok ? "VmRSS/VmHWM" : "VmRSS; VmHWM not resettable", m1.rss - m0.rss, (m1.rss - m0.rss) / mt,
                m1.hwm - m0.rss, (m1.hwm - m0.rss) / mt, m2.rss - m2a.rss, (m2.rss - m2a.rss) / mt,
                m2.hwm - m2a.rss);

    const uint32_t* opp = nullptr;
    check(tsr_tetmesh_arrays(mesh, nullptr, nullptr, &opp), "tsr_tetmesh_arrays");
    std::vector<uint32_t> tsr_opp(opp, opp + 4 * nt);
    tsr_tetmesh_free(mesh);

    std::printf("  timings:\n");
    double ts[2];
    for (int th = 1; th <= 2; ++th) {
        check(tsr_set_num_threads(static_cast<uint32_t>(th)), "tsr_set_num_threads");
        char label[64];
        std::snprintf(label, sizeof label, "Tessera tsr_tetmesh_create, %d thread%s", th, th > 1 ? "s" : "");
        ts[th - 1] = best_of(runs, label, [&] { tsr_tetmesh_free(create(pts, tets, 0)); });
    }

    const Mem v0 = mem();
    double t0 = now_s();
    vtkNew<vtkUnstructuredGrid> ug = make_ugrid(pts, tets);
    const double t_ug = now_s() - t0;
    const Mem v1 = mem();
    std::printf("  (vtkUnstructuredGrid from the arrays: %.3f s, %.1f MiB, not timed below)\n", t_ug, v1.rss - v0.rss);
    std::vector<int64_t> nb1(4 * nt), nb2(4 * nt);
    auto neighbours = [&](vtkIdType begin, vtkIdType end, vtkIdList* ids, vtkIdList* out, std::vector<int64_t>& nb) {
        ids->SetNumberOfIds(3);
        for (vtkIdType c = begin; c < end; ++c) {
            const uint32_t* v = &tets[4 * static_cast<size_t>(c)];
            for (int f = 0; f < 4; ++f) {
                for (int k = 0; k < 3; ++k) ids->SetId(k, v[kFace[f][k]]);
                ug->GetCellNeighbors(c, ids, out);
                nb[4 * static_cast<size_t>(c) + f] = out->GetNumberOfIds() == 1 ? out->GetId(0)
                                                     : out->GetNumberOfIds() == 0 ? -1
                                                                                  : -2;
            }
        }
    };
    double vs[2], links_mib = -1.0;
    vtk_threads(1);
    vs[0] = best_of(runs, "VTK BuildLinks + GetCellNeighbors, 1 thread", [&] {
        const Mem a = mem();
        ug->BuildLinks();
        if (links_mib < 0.0) links_mib = mem().rss - a.rss; // first build (later ones replace it)
        vtkNew<vtkIdList> ids, out;
        neighbours(0, static_cast<vtkIdType>(nt), ids, out, nb1);
    });
    vtk_threads(2);
    vs[1] = best_of(runs, "VTK BuildLinks + GetCellNeighbors, 2 threads", [&] {
        ug->BuildLinks();
        vtkSMPThreadLocalObject<vtkIdList> ids, out;
        vtkSMPTools::For(0, static_cast<vtkIdType>(nt), [&](vtkIdType b, vtkIdType e) {
            neighbours(b, e, ids.Local(), out.Local(), nb2);
        });
    });
    std::printf("  memory (VTK): grid %.1f MiB (%.1f per M tets), links %.1f MiB (%.1f per M tets)\n",
                v1.rss - v0.rss, (v1.rss - v0.rss) / mt, links_mib, links_mib / mt);

    size_t mismatch = 0;
    for (size_t h = 0; h < 4 * nt; ++h) {
        const int64_t want = tsr_opp[h] == TSR_BOUNDARY ? -1 : static_cast<int64_t>(tsr_opp[h] / 4);
        mismatch += nb1[h] != want || nb2[h] != want;
    }
    const size_t boundary = static_cast<size_t>(std::count(tsr_opp.begin(), tsr_opp.end(), TSR_BOUNDARY));
    std::printf("  %zu interior and %zu boundary half-faces; %zu disagree between Tessera and VTK (1 or 2 threads)\n",
                4 * nt - boundary, boundary, mismatch);
    require(mismatch == 0, "VTK's neighbours (1 and 2 threads) equal Tessera's opposite[] on every half-face");
    const std::string what = "linking " + std::to_string(nt) + " tets";
    table.add(what.c_str(), 1, ts[0], vs[0]);
    table.add(what.c_str(), 2, ts[1], vs[1]);
}

// (ii), (iii) Location in CGAL's Delaunay triangulation.
void location(size_t n_sites, size_t n_points, uint64_t seed, int runs, Table& table) {
    std::printf("\n(ii) random-order location: CGAL Delaunay of %zu random sites in [0,1]^3, %zu random points\n",
                n_sites, n_points);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<std::pair<K::Point_3, uint32_t>> sites;
    sites.reserve(n_sites);
    for (size_t i = 0; i < n_sites; ++i) {
        const double x = unit(rng), y = unit(rng), z = unit(rng);
        sites.emplace_back(K::Point_3(x, y, z), static_cast<uint32_t>(i));
    }
    double t0 = now_s();
    Dt dt(sites.begin(), sites.end());
    const double t_dt = now_s() - t0;
    std::vector<double> pts(3 * n_sites);
    for (const auto& s : sites) {
        for (int a = 0; a < 3; ++a) pts[3 * s.second + a] = s.first[a];
    }
    std::vector<uint32_t> tets;
    tets.reserve(4 * dt.number_of_finite_cells());
    uint32_t id = 0;
    for (Dt::Cell_handle c : dt.finite_cell_handles()) {
        c->info() = id++;
        for (int k = 0; k < 4; ++k) tets.push_back(c->vertex(k)->info());
    }
    const size_t nt = tets.size() / 4;
    const double mt = static_cast<double>(nt) / 1e6;
    std::printf("  CGAL triangulation: %zu finite tets in %.3f s (informational)\n", nt, t_dt);

    std::vector<double> q(3 * n_points);
    for (double& x : q) x = unit(rng);

    // Tessera: mesh, first-call index build, memory.
    check(tsr_set_num_threads(2), "tsr_set_num_threads(2)");
    const bool peak_ok = reset_peak();
    const Mem m0 = mem();
    t0 = now_s();
    tsr_tetmesh* mesh = create(pts, tets, 1);
    const double t_create = now_s() - t0;
    const Mem m1 = mem();
    size_t flipped = 1;
    check(tsr_tetmesh_counts(mesh, nullptr, nullptr, &flipped), "tsr_tetmesh_counts");
    reset_peak();
    const Mem m2a = mem();
    t0 = now_s();
    uint32_t first = 0;
    check(tsr_tetmesh_locate(mesh, q.data(), 1, &first), "tsr_tetmesh_locate (first call)");
    const double t_index = now_s() - t0;
    const Mem m2 = mem();
    std::printf("  Tessera: create %.3f s (2 threads, %zu tets flipped), location index on the first call %.3f s "
                "(2 threads)\n",
                t_create, flipped, t_index);
    std::printf("  memory (Tessera, %s): mesh retained %.1f MiB (%.1f per M tets), peak during create +%.1f MiB; "
                "location index retained %.1f MiB (%.1f per M tets), peak +%.1f MiB\n",
                peak_ok ? "VmRSS/VmHWM" : "VmRSS", m1.rss - m0.rss, (m1.rss - m0.rss) / mt, m1.hwm - m0.rss,
                m2.rss - m2a.rss, (m2.rss - m2a.rss) / mt, m2.hwm - m2a.rss);
    require(flipped == 0, "CGAL's finite cells are positively oriented in Tessera's convention");

    // VTK: grid and locator.
    const Mem v0 = mem();
    vtkNew<vtkUnstructuredGrid> ug = make_ugrid(pts, tets);
    const Mem v1 = mem();
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(ug);
    double vb[2];
    for (int th = 1; th <= 2; ++th) {
        vtkSMPTools::Initialize(th);
        t0 = now_s();
        locator->Modified();
        locator->BuildLocator();
        vb[th - 1] = now_s() - t0;
    }
    const Mem v2 = mem();
    std::printf("  VTK: vtkStaticCellLocator::BuildLocator %.3f s (1 thread), %.3f s (2 threads); memory: grid %.1f "
                "MiB (%.1f per M tets), locator %.1f MiB (%.1f per M tets)\n",
                vb[0], vb[1], v1.rss - v0.rss, (v1.rss - v0.rss) / mt, v2.rss - v1.rss, (v2.rss - v1.rss) / mt);

    // One pass of each method over a point order, timed.
    std::vector<uint32_t> tsr_tet(n_points);
    std::vector<vtkIdType> vtk_cell(n_points);
    std::vector<int64_t> cgal_cell(n_points);
    std::vector<char> cgal_tie(n_points);
    auto run_tessera = [&](const std::vector<double>& p, const char* order, double out[2]) {
        std::vector<uint32_t> one;
        for (int th = 1; th <= 2; ++th) {
            check(tsr_set_num_threads(static_cast<uint32_t>(th)), "tsr_set_num_threads");
            char label[96];
            std::snprintf(label, sizeof label, "Tessera tsr_tetmesh_locate, %s, %d thr", order, th);
            out[th - 1] = best_of(runs, label, [&] {
                check(tsr_tetmesh_locate(mesh, p.data(), n_points, tsr_tet.data()), "tsr_tetmesh_locate");
            });
            if (th == 1) one = tsr_tet;
        }
        require(one == tsr_tet, "Tessera's located tets are identical with 1 and 2 threads");
    };
    auto run_vtk = [&](const std::vector<double>& p, const char* order, double out[2]) {
        char label[96];
        vtkSMPTools::Initialize(1);
        std::snprintf(label, sizeof label, "VTK FindCell, %s, 1 thread", order);
        out[0] = best_of(runs, label, [&] {
            vtkNew<vtkGenericCell> cell;
            double pc[3], w[4];
            for (size_t i = 0; i < n_points; ++i) {
                vtk_cell[i] = locator->FindCell(const_cast<double*>(&p[3 * i]), 0.0, cell, pc, w);
            }
        });
        vtkSMPTools::Initialize(2);
        std::snprintf(label, sizeof label, "VTK FindCell, %s, 2 threads (SMP For)", order);
        out[1] = best_of(runs, label, [&] {
            vtkSMPThreadLocalObject<vtkGenericCell> cells;
            vtkSMPTools::For(0, static_cast<vtkIdType>(n_points), [&](vtkIdType b, vtkIdType e) {
                vtkGenericCell* cell = cells.Local();
                double pc[3], w[4];
                for (vtkIdType i = b; i < e; ++i) {
                    vtk_cell[static_cast<size_t>(i)] =
                        locator->FindCell(const_cast<double*>(&p[3 * static_cast<size_t>(i)]), 0.0, cell, pc, w);
                }
            });
        });
    };
    auto run_cgal = [&](const std::vector<double>& p, bool hinted, const char* label, int n_runs) {
        return best_of(n_runs, label, [&] {
            Dt::Cell_handle c = dt.infinite_cell();
            Dt::Locate_type lt;
            int li = 0, lj = 0;
            for (size_t i = 0; i < n_points; ++i) {
                const K::Point_3 x(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
                c = hinted ? dt.locate(x, lt, li, lj, c) : dt.locate(x, lt, li, lj);
                cgal_cell[i] = dt.is_infinite(c) ? -1 : static_cast<int64_t>(c->info());
                cgal_tie[i] = lt != Dt::CELL;
            }
        });
    };
    // Agreement of the last Tessera, VTK and CGAL passes on the points p.
    auto agree = [&](const std::vector<double>& p, const char* order) {
        size_t same_vtk = 0, vtk_tol = 0, bad_vtk = 0, same_cgal = 0, cgal_ties = 0, bad_cgal = 0, outside = 0;
        for (size_t i = 0; i < n_points; ++i) {
            const int64_t t = tsr_tet[i] == TSR_NO_TET ? -1 : static_cast<int64_t>(tsr_tet[i]);
            outside += t < 0;
            bool verify = false;
            if (t == vtk_cell[i]) {
                ++same_vtk;
            } else {
                ++vtk_tol;
                verify = true;
            }
            if (t == cgal_cell[i]) {
                ++same_cgal;
            } else if (cgal_tie[i]) {
                ++cgal_ties;
                verify = true;
            } else {
                ++bad_cgal;
            }
            if (verify && t >= 0) {
                // Tessera's tet must contain the point by its own weights.
                uint32_t tt = TSR_NO_TET;
                double w[4];
                check(tsr_tetmesh_locate_point(mesh, &p[3 * i], tsr_tet[i], &tt, w), "tsr_tetmesh_locate_point");
                bad_vtk += tt != tsr_tet[i] || *std::min_element(w, w + 4) < -1e-12;
            } else if (verify && vtk_cell[i] >= 0 && cgal_cell[i] >= 0) {
                ++bad_vtk; // VTK and CGAL find a tet, Tessera none
            }
        }
        std::printf("  agreement (%s): Tessera = VTK on %zu, differ on %zu (VTK's 1e-3 tolerance or a shared "
                    "face; %zu not explained); Tessera = CGAL on %zu, CGAL facet/edge/vertex ties %zu, other %zu; "
                    "outside %zu\n",
                    order, same_vtk, vtk_tol, bad_vtk, same_cgal, cgal_ties, bad_cgal, outside);
        require(bad_vtk == 0 && bad_cgal == 0 && same_vtk > n_points * 9 / 10,
                "Tessera agrees with VTK and CGAL except on ties and VTK's tolerance band");
    };

    std::printf("  timings:\n");
    double tr[2], vr[2], tc[2], vc[2];
    run_tessera(q, "random", tr);
    run_vtk(q, "random", vr);
    const double cr = run_cgal(q, false, "CGAL locate(p), random, no hint, 1 thread", 1);
    agree(q, "random order");

    std::printf("\n(iii) coherent location: the same points in Hilbert order (CGAL::hilbert_sort)\n");
    std::vector<K::Point_3> sorted;
    sorted.reserve(n_points);
    for (size_t i = 0; i < n_points; ++i) sorted.emplace_back(q[3 * i], q[3 * i + 1], q[3 * i + 2]);
    CGAL::hilbert_sort(sorted.begin(), sorted.end());
    std::vector<double> qs(3 * n_points);
    for (size_t i = 0; i < n_points; ++i)
        for (int a = 0; a < 3; ++a) qs[3 * i + a] = sorted[i][a];
    std::printf("  timings:\n");
    run_tessera(qs, "Hilbert", tc);
    const double cc = run_cgal(qs, true, "CGAL locate(p, previous), Hilbert, 1 thread", runs);
    run_vtk(qs, "Hilbert", vc);
    agree(qs, "Hilbert order");
    tsr_tetmesh_free(mesh);

    const std::string r = "random location, " + std::to_string(n_points) + " pts (VTK)";
    const std::string rc = "random location (CGAL, no hint: from infinity)";
    const std::string c = "Hilbert location (CGAL with hint)";
    const std::string cv = "Hilbert location (VTK)";
    table.add("location index (first locate / BuildLocator)", 2, t_index, vb[1]);
    table.add(r.c_str(), 1, tr[0], vr[0]);
    table.add(r.c_str(), 2, tr[1], vr[1]);
    table.add(rc.c_str(), 1, tr[0], cr);
    table.add(c.c_str(), 1, tc[0], cc);
    table.add(c.c_str(), 2, tc[1], cc);
    table.add(cv.c_str(), 1, tc[0], vc[0]);
    table.add(cv.c_str(), 2, tc[1], vc[1]);
}

} // namespace

int main(int argc, char** argv) {
    size_t grid = 100, sites = 200000, points = 1000000, seed = 20260614;
    int runs = 3;
    mallopt(M_MMAP_THRESHOLD, 128 * 1024); // see (iv) above
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--grid" || a == "--sites" || a == "--points" || a == "--runs" || a == "--seed") && i + 1 < argc) {
            const size_t v = parse_size(argv[++i], a.c_str());
            if (a == "--grid") grid = std::max<size_t>(v, 2);
            if (a == "--sites") sites = std::max<size_t>(v, 4);
            if (a == "--points") points = v;
            if (a == "--runs") runs = static_cast<int>(v);
            if (a == "--seed") seed = v;
        } else {
            std::fprintf(stderr, "usage: %s [--grid N] [--sites N] [--points N] [--runs N] [--seed N]\n", argv[0]);
            return 2;
        }
    }
    std::printf("machine: %ld online CPUs (nproc), hardware_concurrency %u, CPU: %s\n",
                sysconf(_SC_NPROCESSORS_ONLN), std::thread::hardware_concurrency(), cpu_model().c_str());
    std::printf("Tessera %s; VTK %s, vtkSMPTools backend: %s; CGAL %s (Epick); best of %d runs, seed %zu\n",
                tsr_version_string(), vtkVersion::GetVTKVersion(), vtkSMPTools::GetBackend(), CGAL_VERSION_STR, runs,
                seed);
    Table table;
    linking(grid, runs, table);
    location(sites, points, seed, runs, table);

    std::printf("\n| %-46s | threads | Tessera s | reference s | ref/Tessera |\n", "operation (reference)");
    std::printf("|:%s|--------:|----------:|------------:|------------:|\n", std::string(47, '-').c_str());
    for (const std::string& r : table.rows) std::printf("%s\n", r.c_str());
    if (!ok) {
        std::fprintf(stderr, "\ntet: the results do not agree; the timings are not comparable\n");
        return 1;
    }
    return 0;
}
