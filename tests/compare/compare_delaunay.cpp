// compare_delaunay: Tessera's Delaunay tetrahedralization (tsr_delaunay)
// against CGAL 5.5's Delaunay_triangulation_3<Epick> and TetGen 1.5's
// tetrahedralize("Q"), with CGAL's exact (filtered) predicates as the judge.
//
//   compare_delaunay random      (a) 10,000 and 100,000 uniform random points
//                                in [0,1]^3: the tet set (each tet as its
//                                sorted 4 vertex indices) equals CGAL's finite
//                                cells and TetGen's tets
//   compare_delaunay grid        (b) the 20x20x20 grid (cospherical
//                                everywhere): validity; CGAL's and TetGen's
//                                counts and shared tets reported only
//   compare_delaunay sphere      (c) 1,014 exactly cospherical integer points
//                                (every x^2+y^2+z^2 = 169^2), 986 random
//                                points on that sphere, and its centre
//   compare_delaunay duplicates  (c) random points with repeated ones (and
//                                -0.0 = +0.0): tsr_tetmesh_duplicates, tets
//   compare_delaunay real        (c) kitten.xyz and radar.xyz, scanned point
//                                sets from CGAL's data (Debian's libcgal-demo);
//                                skipped (exit 77) when absent, required when
//                                TSR_REAL_DATA_ROOT is set
//
// Validity, checked on every case with exact predicates (any violation fails):
//  * every tet positively oriented and non-flat: CGAL::orientation (exact)
//    is POSITIVE, which is det[x1-x0, x2-x0, x3-x0] > 0 (checked below on
//    the unit tet);
//  * the mesh keeps all input points in input order; the tets use exactly
//    the distinct points (lowest index of equal ones), no merged duplicate;
//  * opposite[] links each interior half-face to a half-face of another tet
//    with the same 3 vertices, and back; independently, sorting all face
//    triples, every triple occurs once (then opposite[] is TSR_BOUNDARY) or
//    twice (then the two half-faces are linked), never more;
//  * empty sphere: for every interior face, the neighbour's opposite vertex
//    is not strictly inside the tet's circumsphere (side_of_oriented_sphere
//    is not ON_POSITIVE_SIDE: for a positively oriented tet the positive
//    side is the bounded one, checked below). Local Delaunay on every face
//    of a tetrahedralization of the hull implies the global property;
//  * the boundary (tsr_tetmesh_boundary_triangles) is the tets' boundary
//    half-faces, counter-clockwise seen from outside (the tet's 4th vertex is
//    on the NEGATIVE side), a closed surface (each directed edge once) that is
//    convex at every edge; its triangle count equals CGAL's hull facets;
//  * total volume (tsr_tetmesh_quality_stats) equals the hull volume
//    (19^3 for the grid; else CGAL's finite cells, summed in long double)
//    within 1e-12 relative: each tet volume is a double determinant (error
//    a few ulps of edge^3, so ~1e-14 of the total over all tets) and Tessera
//    sums in fixed chunks of 4096 tets, so the summation error is at most
//    ~(4096 + n/4096) ulps < 5e-13 for these sizes. On the integer grid the
//    determinants are also summed exactly here (int64) and must be 6*19^3;
//  * the result is bit-identical with 1 thread and with the default pool.
//
// On degenerate input (grid, sphere) the Delaunay tetrahedralization is not
// unique: CGAL and TetGen break ties differently (they share no tet on a
// grid), so there the counts and shared tets are printed, not asserted.
// The tet sets are compared only where the input is in general position,
// which for the real scans is established first with CGAL: no finite cell
// has a cospherical neighbour vertex and no two adjacent hull facets are
// coplanar (else the test compares validity and counts only and says so).
//
// CGAL and TetGen are included before tessera.h, CGAL before TetGen (whose
// header defines the macro REAL).
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/version.h>

#define TETLIBRARY
#include <tetgen.h>

#include <tessera.h>

#include "compare_common.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
using Dt = CGAL::Delaunay_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb>>;
using Tet = std::array<uint32_t, 4>;
using Tri = std::array<uint32_t, 3>;

constexpr int kSkip = 77; // ctest SKIP_RETURN_CODE
// Tessera's half-face order: face f is opposite local vertex f.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {1, 0, 2}};

double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class A> A sorted(A a) {
    std::sort(a.begin(), a.end());
    return a;
}

// Each tet's vertices sorted, then the list sorted.
std::vector<Tet> tet_set(const uint32_t* tets, size_t n) {
    std::vector<Tet> s(n);
    for (size_t t = 0; t < n; ++t) s[t] = sorted(Tet{tets[4 * t], tets[4 * t + 1], tets[4 * t + 2], tets[4 * t + 3]});
    std::sort(s.begin(), s.end());
    return s;
}

size_t shared(const std::vector<Tet>& a, const std::vector<Tet>& b) {
    size_t n = 0;
    for (size_t i = 0, j = 0; i < a.size() && j < b.size();) {
        if (a[i] < b[j]) {
            ++i;
        } else if (b[j] < a[i]) {
            ++j;
        } else {
            ++n, ++i, ++j;
        }
    }
    return n;
}

struct Input {
    std::string name;
    std::vector<double> xyz; // 3 per point
    size_t size() const { return xyz.size() / 3; }
    P point(size_t i) const { return P(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); }
};

// The lowest index of the points equal to each point (-0.0 == +0.0).
std::vector<uint32_t> lowest_equal(const Input& in) {
    std::map<std::array<double, 3>, uint32_t> first;
    std::vector<uint32_t> keep(in.size());
    for (size_t i = 0; i < in.size(); ++i) {
        const std::array<double, 3> key{in.xyz[3 * i] + 0.0, in.xyz[3 * i + 1] + 0.0, in.xyz[3 * i + 2] + 0.0};
        keep[i] = first.emplace(key, static_cast<uint32_t>(i)).first->second;
    }
    return keep;
}

// CGAL's triangulation of the distinct points (the lowest index of equal
// ones), vertices carrying their input index.
struct Cgal {
    std::vector<Tet> tets; // finite cells, sorted
    size_t hull_facets = 0;
    long double volume = 0.0L; // sum of the finite cells' volumes
    size_t cospherical = 0;    // finite cell + neighbour vertex on its sphere (each pair once)
    size_t coplanar_hull = 0;  // adjacent coplanar hull facets (each pair once)
    double seconds = 0.0;
};

Cgal cgal_delaunay(const Input& in, const std::vector<uint32_t>& keep) {
    std::vector<std::pair<P, uint32_t>> v;
    for (size_t i = 0; i < in.size(); ++i) {
        if (keep[i] == i) v.emplace_back(in.point(i), static_cast<uint32_t>(i));
    }
    Cgal c;
    const double t0 = now_s();
    Dt dt(v.begin(), v.end());
    c.seconds = now_s() - t0;
    for (Dt::Cell_handle h : dt.finite_cell_handles()) {
        c.tets.push_back(sorted(Tet{h->vertex(0)->info(), h->vertex(1)->info(), h->vertex(2)->info(),
                                    h->vertex(3)->info()}));
        const P& p0 = h->vertex(0)->point();
        c.volume += static_cast<long double>(CGAL::volume(p0, h->vertex(1)->point(), h->vertex(2)->point(),
                                                          h->vertex(3)->point()));
        for (int f = 0; f < 4; ++f) {
            const Dt::Cell_handle n = h->neighbor(f);
            if (dt.is_infinite(n) || &*n < &*h) continue;
            const P& w = n->vertex(n->index(h))->point();
            c.cospherical += dt.side_of_sphere(h, w) == CGAL::ON_BOUNDARY;
        }
    }
    for (Dt::Cell_handle h : dt.all_cell_handles()) {
        if (!dt.is_infinite(h)) continue;
        ++c.hull_facets;
        const int i = h->index(dt.infinite_vertex());
        for (int f = 0; f < 4; ++f) {
            const Dt::Cell_handle n = h->neighbor(f);
            if (f == i || !dt.is_infinite(n) || &*n < &*h) continue;
            // n shares a hull edge of h's facet; w is the far vertex of n's facet.
            const P& w = n->vertex(n->index(h))->point();
            std::array<P, 3> tri;
            for (int k = 0, m = 0; k < 4; ++k)
                if (k != i) tri[m++] = h->vertex(k)->point();
            c.coplanar_hull += CGAL::orientation(tri[0], tri[1], tri[2], w) == CGAL::COPLANAR;
        }
    }
    std::sort(c.tets.begin(), c.tets.end());
    return c;
}

// TetGen's tetrahedralize("Q") (Delaunay of the points, quiet), 0-based.
std::vector<Tet> tetgen_delaunay(const Input& in, double& seconds, size_t& positive) {
    tetgenio tin, tout;
    tin.firstnumber = 0;
    tin.numberofpoints = static_cast<int>(in.size());
    tin.pointlist = new REAL[in.xyz.size()];
    std::copy(in.xyz.begin(), in.xyz.end(), tin.pointlist);
    const double t0 = now_s();
    tetrahedralize(const_cast<char*>("Q"), &tin, &tout);
    seconds = now_s() - t0;
    expect(tout.firstnumber == 0 && tout.numberofcorners == 4 && tout.numberofpoints == tin.numberofpoints,
           "TetGen: 0-based output (firstnumber 0), 4 corners per tet, no added points");
    const size_t nt = static_cast<size_t>(tout.numberoftetrahedra);
    std::vector<uint32_t> t(4 * nt);
    bool in_range = true;
    positive = 0;
    for (size_t i = 0; i < 4 * nt; ++i) {
        in_range = in_range && tout.tetrahedronlist[i] >= 0 && static_cast<size_t>(tout.tetrahedronlist[i]) < in.size();
        t[i] = static_cast<uint32_t>(tout.tetrahedronlist[i]);
    }
    expect(in_range, "TetGen: every tet index in [0, n)");
    if (!in_range) return {};
    for (size_t i = 0; i < nt; ++i) {
        positive += CGAL::orientation(in.point(t[4 * i]), in.point(t[4 * i + 1]), in.point(t[4 * i + 2]),
                                      in.point(t[4 * i + 3])) == CGAL::POSITIVE;
    }
    return tet_set(t.data(), nt);
}

// Tessera's Delaunay mesh and its arrays.
struct Mesh {
    tsr_tetmesh* m = nullptr;
    size_t np = 0, nt = 0;
    const double* pts = nullptr;
    const uint32_t *tets = nullptr, *opp = nullptr;
    double seconds = 0.0;
    explicit Mesh(const Input& in) {
        const double t0 = now_s();
        check_status(tsr_delaunay(in.xyz.data(), in.size(), &m), "tsr_delaunay");
        seconds = now_s() - t0;
        check_status(tsr_tetmesh_counts(m, &np, &nt, nullptr), "tsr_tetmesh_counts");
        check_status(tsr_tetmesh_arrays(m, &pts, &tets, &opp), "tsr_tetmesh_arrays");
    }
    ~Mesh() { tsr_tetmesh_free(m); }
    Mesh(const Mesh&) = delete;
    Mesh& operator=(const Mesh&) = delete;
};

// CGAL's sign conventions, as used by the checks.
void check_conventions() {
    const P o(0, 0, 0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    // det[x - o, y - o, z - o] = 1 > 0: Tessera's positive orientation.
    const bool ok = CGAL::orientation(o, x, y, z) == CGAL::POSITIVE &&
                    CGAL::side_of_oriented_sphere(o, x, y, z, P(0.25, 0.25, 0.25)) == CGAL::ON_POSITIVE_SIDE &&
                    CGAL::side_of_oriented_sphere(o, x, y, z, P(2, 2, 2)) == CGAL::ON_NEGATIVE_SIDE &&
                    CGAL::side_of_oriented_sphere(o, x, y, z, P(1, 1, 1)) == CGAL::ON_ORIENTED_BOUNDARY;
    expect(ok, "CGAL: orientation POSITIVE = det[x1-x0,x2-x0,x3-x0] > 0; inside the sphere of a positive tet = "
               "ON_POSITIVE_SIDE");
}

// The validity checks listed at the top; hull_volume < 0: none known.
void validate(const Input& in, const Mesh& mesh, const std::vector<uint32_t>& keep, const Cgal& cgal,
              double hull_volume) {
    const size_t n = in.size(), nt = mesh.nt;
    expect(mesh.np == n && std::memcmp(mesh.pts, in.xyz.data(), in.xyz.size() * sizeof(double)) == 0,
           "the mesh keeps every input point, in input order, bit for bit");
    // Vertices used.
    std::vector<char> used(n, 0);
    bool in_range = true;
    for (size_t i = 0; i < 4 * nt; ++i) {
        in_range = in_range && mesh.tets[i] < n;
        if (in_range) used[mesh.tets[i]] = 1;
    }
    expect(in_range, "every tet index < n_points");
    if (!in_range) return;
    size_t wrong_use = 0, distinct = 0;
    for (size_t i = 0; i < n; ++i) {
        distinct += keep[i] == i;
        wrong_use += used[i] != (keep[i] == i);
    }
    std::printf("  %zu points (%zu distinct), %zu tets, %zu hull facets; CGAL %zu tets, %zu hull facets\n", n,
                distinct, nt, static_cast<size_t>(std::count(mesh.opp, mesh.opp + 4 * nt, TSR_BOUNDARY)),
                cgal.tets.size(),
                cgal.hull_facets);
    expect(wrong_use == 0, "the tets use exactly the distinct points (lowest index of equal ones)");

    std::vector<P> pts(n);
    for (size_t i = 0; i < n; ++i) pts[i] = in.point(i);
    auto corner = [&](size_t t, int k) -> const P& { return pts[mesh.tets[4 * t + k]]; };
    auto face = [&](uint32_t h) {
        const size_t t = h / 4;
        const int f = static_cast<int>(h % 4);
        return Tri{mesh.tets[4 * t + kFace[f][0]], mesh.tets[4 * t + kFace[f][1]], mesh.tets[4 * t + kFace[f][2]]};
    };

    size_t not_positive = 0;
    for (size_t t = 0; t < nt; ++t) {
        not_positive += CGAL::orientation(corner(t, 0), corner(t, 1), corner(t, 2), corner(t, 3)) != CGAL::POSITIVE;
    }
    expect(not_positive == 0, "every tet positively oriented and non-flat (exact orientation)");

    // opposite[] and an independent count of the face triples.
    size_t bad_link = 0, interior = 0;
    for (uint32_t h = 0; h < 4 * nt; ++h) {
        const uint32_t o = mesh.opp[h];
        if (o == TSR_BOUNDARY) continue;
        ++interior;
        bad_link += o >= 4 * nt || o / 4 == h / 4 || mesh.opp[o] != h || sorted(face(o)) != sorted(face(h));
    }
    std::vector<std::pair<Tri, uint32_t>> faces(4 * nt);
    for (uint32_t h = 0; h < 4 * nt; ++h) faces[h] = {sorted(face(h)), h};
    std::sort(faces.begin(), faces.end());
    size_t once = 0, twice = 0, more = 0, disagree = 0;
    for (size_t i = 0; i < faces.size();) {
        size_t j = i;
        while (j < faces.size() && faces[j].first == faces[i].first) ++j;
        const uint32_t a = faces[i].second;
        if (j - i == 1) {
            ++once;
            disagree += mesh.opp[a] != TSR_BOUNDARY;
        } else if (j - i == 2) {
            ++twice;
            const uint32_t b = faces[i + 1].second;
            disagree += mesh.opp[a] != b || mesh.opp[b] != a;
        } else {
            ++more;
        }
        i = j;
    }
    std::printf("  face triples: %zu on one tet, %zu on two, %zu on more; %zu interior half-faces\n", once, twice,
                more, interior);
    expect(bad_link == 0, "opposite[]: every interior half-face links to another tet's same face, and back");
    expect(more == 0 && disagree == 0 && 2 * twice == interior,
           "every face triple is on one tet (TSR_BOUNDARY) or two (linked), never more");

    // Empty sphere across every interior face.
    size_t inside = 0, on_sphere = 0;
    for (uint32_t h = 0; h < 4 * nt; ++h) {
        const uint32_t o = mesh.opp[h];
        if (o == TSR_BOUNDARY || o >= 4 * nt) continue;
        const size_t t = h / 4;
        const CGAL::Oriented_side s = CGAL::side_of_oriented_sphere(corner(t, 0), corner(t, 1), corner(t, 2),
                                                                    corner(t, 3), pts[mesh.tets[o]]);
        inside += s == CGAL::ON_POSITIVE_SIDE;
        on_sphere += s == CGAL::ON_ORIENTED_BOUNDARY;
    }
    std::printf("  empty sphere: %zu interior half-faces whose neighbour vertex is on the circumsphere (ties), %zu "
                "strictly inside\n",
                on_sphere, inside);
    expect(inside == 0, "empty sphere: no neighbour vertex strictly inside a tet's circumsphere (exact)");

    // Boundary triangles: the boundary half-faces, outward, closed, convex.
    size_t nf = 0, nb = 0;
    check_status(tsr_tetmesh_boundary_faces(mesh.m, nullptr, 0, &nf), "tsr_tetmesh_boundary_faces");
    check_status(tsr_tetmesh_boundary_triangles(mesh.m, nullptr, 0, &nb), "tsr_tetmesh_boundary_triangles");
    std::vector<uint32_t> bf(nf), tri(3 * nb);
    check_status(tsr_tetmesh_boundary_faces(mesh.m, bf.data(), nf, &nf), "tsr_tetmesh_boundary_faces");
    check_status(tsr_tetmesh_boundary_triangles(mesh.m, tri.data(), nb, &nb), "tsr_tetmesh_boundary_triangles");
    size_t bad_tri = 0;
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_far; // directed edge -> far vertex of its triangle
    bool edges_once = true;
    for (size_t k = 0; k < nb && nb == nf; ++k) {
        const uint32_t h = bf[k];
        const Tri tr{tri[3 * k], tri[3 * k + 1], tri[3 * k + 2]};
        bad_tri += h >= 4 * nt || mesh.opp[h] != TSR_BOUNDARY || sorted(tr) != sorted(face(h)) ||
                   CGAL::orientation(pts[tr[0]], pts[tr[1]], pts[tr[2]], corner(h / 4, static_cast<int>(h % 4))) !=
                       CGAL::NEGATIVE;
        for (int e = 0; e < 3; ++e) {
            edges_once = edge_far.emplace(std::make_pair(tr[e], tr[(e + 1) % 3]), tr[(e + 2) % 3]).second && edges_once;
        }
    }
    size_t reflex = 0, unmatched = 0;
    for (size_t k = 0; k < nb && nb == nf; ++k) {
        const uint32_t* tr = &tri[3 * k];
        for (int e = 0; e < 3; ++e) {
            const auto it = edge_far.find({tr[(e + 1) % 3], tr[e]});
            if (it == edge_far.end()) {
                ++unmatched;
            } else {
                reflex +=
                    CGAL::orientation(pts[tr[0]], pts[tr[1]], pts[tr[2]], pts[it->second]) == CGAL::POSITIVE;
            }
        }
    }
    expect(nb == nf && nb == once && bad_tri == 0,
           "boundary triangles = the boundary half-faces, counter-clockwise seen from outside");
    expect(edges_once && unmatched == 0 && reflex == 0,
           "the boundary is closed (each directed edge once, reversed once) and convex at every edge");
    expect(nb == cgal.hull_facets, "as many boundary triangles as CGAL's hull facets");

    // Volume.
    tsr_tet_quality_stats qs;
    check_status(tsr_tetmesh_quality_stats(mesh.m, &qs), "tsr_tetmesh_quality_stats");
    const double want = hull_volume >= 0.0 ? hull_volume : static_cast<double>(cgal.volume);
    const double rel = std::fabs(qs.total_volume - want) / want;
    std::printf("  total volume %.17g, hull %.17g (%s): relative difference %.2e; smallest tet volume %.3g\n",
                qs.total_volume, want, hull_volume >= 0.0 ? "exact" : "CGAL's cells", rel, qs.volume.min);
    expect(rel <= 1e-12, "total volume = hull volume within 1e-12 relative");

    // The thread count does not change the tets (their order and rotation
    // follow the schedule); one thread is reproducible bit for bit.
    check_status(tsr_set_num_threads(1), "tsr_set_num_threads(1)");
    {
        const Mesh one(in), again(in);
        expect(one.nt == nt && tet_set(one.tets, nt) == tet_set(mesh.tets, nt),
               "the tets with 1 thread equal those with the default pool");
        expect(again.nt == nt && std::equal(one.tets, one.tets + 4 * nt, again.tets) &&
                   std::equal(one.opp, one.opp + 4 * nt, again.opp),
               "1 thread: tets and opposite[] equal bit for bit between runs");
    }
    check_status(tsr_set_num_threads(0), "tsr_set_num_threads(0)");
}

// How a case's tet set is compared: asserted equal to the references
// (general position), reported only (degenerate), or either as CGAL finds
// the input.
enum class Sets { Equal, Report, Auto };

// Validity, and the tet sets against CGAL (and TetGen when `tetgen`).
void run_case(const Input& in, Sets sets, bool tetgen, double hull_volume = -1.0) {
    std::printf("\n-- %s\n", in.name.c_str());
    const std::vector<uint32_t> keep = lowest_equal(in);
    const Mesh mesh(in);
    const Cgal cgal = cgal_delaunay(in, keep);
    const bool general = cgal.cospherical == 0 && cgal.coplanar_hull == 0;
    std::printf("  Tessera %.3f s, CGAL %.3f s (informational); CGAL's triangulation has %zu cells with a "
                "cospherical neighbour vertex and %zu coplanar adjacent hull facets: %s\n",
                mesh.seconds, cgal.seconds, cgal.cospherical, cgal.coplanar_hull,
                general ? "general position" : "degenerate input");
    const bool unique = sets == Sets::Equal || (sets == Sets::Auto && general);
    if (sets == Sets::Auto) {
        std::printf("  %s\n", unique ? "the Delaunay tetrahedralization is unique: tet sets compared"
                                     : "degenerate: validity and counts only, tet sets reported");
    }
    validate(in, mesh, keep, cgal, hull_volume);
    const std::vector<Tet> mine = tet_set(mesh.tets, mesh.nt);
    const size_t with_cgal = shared(mine, cgal.tets);
    std::printf("  tets: Tessera %zu, CGAL %zu, shared %zu\n", mine.size(), cgal.tets.size(), with_cgal);
    if (unique) expect(mine == cgal.tets, "the tet set equals CGAL's finite cells");
    if (tetgen) {
        double s = 0.0;
        size_t positive = 0;
        const std::vector<Tet> tg = tetgen_delaunay(in, s, positive);
        std::printf("  TetGen %zu tets (%zu positively oriented in Tessera's convention) in %.3f s; shared with "
                    "Tessera %zu, with CGAL %zu\n",
                    tg.size(), positive, s, shared(mine, tg), shared(cgal.tets, tg));
        if (unique) expect(mine == tg, "the tet set equals TetGen's");
    }
}

std::mt19937_64 rng(20260614);
double unit() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); }

Input random_points(size_t n) {
    Input in{std::to_string(n) + " uniform random points in [0,1]^3", std::vector<double>(3 * n)};
    for (double& x : in.xyz) x = unit();
    return in;
}

int run_random() {
    for (size_t n : {size_t(10000), size_t(100000)}) run_case(random_points(n), Sets::Equal, true);
    return 0;
}

int run_grid() {
    const int g = 20;
    Input in{"20x20x20 grid, unit spacing (integer coordinates)", {}};
    for (int k = 0; k < g; ++k)
        for (int j = 0; j < g; ++j)
            for (int i = 0; i < g; ++i) in.xyz.insert(in.xyz.end(), {double(i), double(j), double(k)});
    run_case(in, Sets::Report, true, 19.0 * 19.0 * 19.0);
    // Exact volume: integer coordinates, so the determinants are exact integers.
    const Mesh mesh(in);
    int64_t det_sum = 0;
    for (size_t t = 0; t < mesh.nt; ++t) {
        int64_t c[4][3];
        for (int v = 0; v < 4; ++v)
            for (int a = 0; a < 3; ++a) c[v][a] = static_cast<int64_t>(mesh.pts[3 * mesh.tets[4 * t + v] + a]);
        int64_t e[3][3];
        for (int v = 0; v < 3; ++v)
            for (int a = 0; a < 3; ++a) e[v][a] = c[v + 1][a] - c[0][a];
        det_sum += e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                   e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    }
    std::printf("  exact sum of det[x1-x0,x2-x0,x3-x0] = %lld (6*19^3 = %d); %.3f tets per cube\n",
                static_cast<long long>(det_sum), 6 * 19 * 19 * 19, static_cast<double>(mesh.nt) / (19.0 * 19 * 19));
    expect(det_sum == 6 * 19 * 19 * 19, "exact volume: the determinants sum to 6*19^3");
    return 0;
}

int run_sphere() {
    const int r = 169; // 13^2: 1,014 integer points on the sphere of radius 169
    Input in{"", {0.0, 0.0, 0.0}};
    for (int a = -r; a <= r; ++a)
        for (int b = -r; b <= r; ++b) {
            const int c2 = r * r - a * a - b * b;
            const int c = c2 < 0 ? -1 : static_cast<int>(std::lround(std::sqrt(c2)));
            if (c < 0 || c * c != c2) continue;
            in.xyz.insert(in.xyz.end(), {double(a), double(b), double(c)});
            if (c > 0) in.xyz.insert(in.xyz.end(), {double(a), double(b), double(-c)});
        }
    const size_t exact = in.size() - 1;
    std::normal_distribution<double> gauss;
    while (in.size() < 2001) {
        const double x = gauss(rng), y = gauss(rng), z = gauss(rng), s = r / std::sqrt(x * x + y * y + z * z);
        in.xyz.insert(in.xyz.end(), {s * x, s * y, s * z});
    }
    // Shuffle, keeping the centre at a random place too.
    std::vector<size_t> perm(in.size());
    for (size_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    Input sh{"sphere of radius 169: centre, " + std::to_string(exact) + " exact integer points (x^2+y^2+z^2 = 169^2) " +
                 "and " + std::to_string(2000 - exact) + " random points on it",
             std::vector<double>(in.xyz.size())};
    for (size_t i = 0; i < perm.size(); ++i) std::copy_n(&in.xyz[3 * perm[i]], 3, &sh.xyz[3 * i]);
    run_case(sh, Sets::Report, true);
    return 0;
}

int run_duplicates() {
    const size_t unique_n = 3000, copies = 1500;
    Input base = random_points(unique_n);
    Input in{"", {}};
    std::vector<size_t> src(unique_n + copies);
    for (size_t i = 0; i < src.size(); ++i) src[i] = i < unique_n ? i : static_cast<size_t>(rng() % unique_n);
    std::shuffle(src.begin(), src.end(), rng); // copies land before and after their originals
    for (size_t s : src) in.xyz.insert(in.xyz.end(), &base.xyz[3 * s], &base.xyz[3 * s + 3]);
    // -0.0 and +0.0 are equal coordinates.
    in.xyz.insert(in.xyz.end(), {0.0, 0.5, 0.5, 0.25, 0.75, 1.0, -0.0, 0.5, 0.5, 0.25, 0.75, 1.0});
    in.name = std::to_string(in.size()) + " points: " + std::to_string(unique_n) + " random ones in [0,1]^3 and " +
              std::to_string(copies) + " copies of them, shuffled; (0,.5,.5) and (-0.0,.5,.5); (.25,.75,1) twice";
    run_case(in, Sets::Equal, false);

    const Mesh mesh(in);
    const std::vector<uint32_t> keep = lowest_equal(in);
    std::vector<uint32_t> want;
    for (size_t i = 0; i < keep.size(); ++i)
        if (keep[i] != i) want.insert(want.end(), {static_cast<uint32_t>(i), keep[i]});
    const uint32_t* pairs = nullptr;
    size_t count = 0;
    check_status(tsr_tetmesh_duplicates(mesh.m, &pairs, &count), "tsr_tetmesh_duplicates");
    std::printf("  tsr_tetmesh_duplicates: %zu pairs (expected %zu)\n", count, want.size() / 2);
    expect(count == want.size() / 2 && std::equal(want.begin(), want.end(), pairs),
           "tsr_tetmesh_duplicates lists every (duplicate, lowest equal index), sorted by duplicate");
    return 0;
}

bool exists(const std::string& p) {
    struct stat st;
    return stat(p.c_str(), &st) == 0;
}

int run_real() {
    // Lines "x y z [nx ny nz]": the position is the first three numbers.
    const struct {
        const char* file;
        size_t points;
        const char* what;
    } sets[] = {{"kitten.xyz", 5210, "a scanned figurine"},
                {"radar.xyz", 20950, "a radar scan, every point on the hull"}};
    const char* root = std::getenv("TSR_REAL_DATA_ROOT");
    for (const auto& set : sets) {
        const std::string rel = std::string("/usr/share/doc/libcgal-dev/data/points_3/") + set.file;
        const std::string path = (root ? root : "") + rel;
        if (!exists(path)) {
            if (root) {
                std::printf("FAIL: %s missing under TSR_REAL_DATA_ROOT\n", path.c_str());
                return 1;
            }
            std::printf("skipped: %s not found (unpack data.tar.gz of Debian's libcgal-demo, or run "
                        "./scripts/test)\n",
                        rel.c_str());
            return kSkip;
        }
        Input in{std::string(set.file) + " (CGAL's data, Debian libcgal-demo): " + set.what, {}};
        std::ifstream f(path);
        std::string line;
        while (std::getline(f, line)) {
            std::istringstream ls(line);
            double x, y, z;
            if (ls >> x >> y >> z) in.xyz.insert(in.xyz.end(), {x, y, z});
        }
        std::printf("\n%s: %zu points\n", path.c_str(), in.size());
        expect(in.size() == set.points, "the file has its points");
        run_case(in, Sets::Auto, true); // general position or not: CGAL tells (see the top)
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    const std::string what = argc > 1 ? argv[1] : "";
    int (*run)() = what == "random"       ? run_random
                   : what == "grid"       ? run_grid
                   : what == "sphere"     ? run_sphere
                   : what == "duplicates" ? run_duplicates
                   : what == "real"       ? run_real
                                          : nullptr;
    if (run == nullptr) {
        std::fprintf(stderr, "usage: %s random|grid|sphere|duplicates|real\n", argv[0]);
        return 2;
    }
    std::printf("Tessera %s (tsr_delaunay, %u threads) vs CGAL %s Delaunay_triangulation_3<Epick> and TetGen 1.5 "
                "tetrahedralize(\"Q\")\n",
                tsr_version_string(), tsr_get_num_threads(), CGAL_VERSION_STR);
    check_conventions();
    const int rc = run();
    if (rc != 0) return rc;
    std::printf("\n%s: %d failure(s)\n", failures ? "FAILED" : "PASSED", failures);
    return failures ? 1 : 0;
}
