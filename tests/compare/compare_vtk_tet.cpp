// compare_vtk_tet: Tessera's tetrahedral mesh (tsr_tetmesh_*: half-face
// linking, point location by a walk with exact orientation predicates,
// barycentric interpolation in double) against VTK 9.1: a vtkUnstructuredGrid
// of VTK_TETRA cells, located with vtkStaticCellLocator, interpolated with
// vtkTetra's weights, and its neighbours from BuildLinks + GetCellNeighbors.
//
//   compare_vtk_tet grid   (a) a 64^3 vtkImageData carrying a Marschner-Lobb
//                          field (double) split into tets by
//                          vtkDataSetTriangleFilter: 1,000,000 points;
//                          (b) neighbours and boundary on a 24^3 image
//   compare_vtk_tet fire   (c) fire_ug.vtu (Debian's mayavi2 package: a CFD
//                          hexahedral grid with temperature "t"), split by
//                          vtkDataSetTriangleFilter: (a) with 1,000,000
//                          points and (b). Skipped (exit 77) when the file is
//                          absent; required when TSR_REAL_DATA_ROOT is set.
//
// What VTK computes (VTK 9.1 sources: vtkDataSetTriangleFilter.cxx,
// vtkTetra.cxx, vtkStaticCellLocator.cxx):
//  * vtkDataSetTriangleFilter splits each voxel of image data into 5 tets,
//    alternating with the parity of i+j+k so that the face diagonals of
//    neighbouring voxels match, and stores the points as float (a new
//    vtkPoints). Hexahedra of an unstructured grid go through
//    vtkOrderedTriangulator's templates, whose choices depend on global point
//    ids, so shared faces are split the same way on both sides. The tets
//    come in either orientation: Tessera gets them with fix_orientation = 1,
//    which swaps local vertices 2 and 3 of negative tets (tets are compared
//    as vertex sets, faces as sorted triples).
//  * vtkStaticCellLocator::FindCell ignores its tolerance argument. It
//    returns the first cell of the point's bin whose bounding box contains
//    the point and for which vtkTetra::EvaluatePosition returns 1, i.e. whose
//    barycentric coordinates (Cramer's rule on [x1-x0, x2-x0, x3-x0], double)
//    all lie in [-0.001, 1.001]. So VTK calls a point "inside" a tet up to
//    1e-3 (parametric) outside it: near a face it may return the neighbour
//    that does not contain the point, and near the boundary it finds points
//    that are outside the mesh. Tessera decides containment exactly.
//    Which of several accepting cells VTK returns changes from run to run
//    (BuildLocator sorts the bins' cell lists with an unstable parallel
//    sort), so the split of the counts below between "same", "tie" and
//    "VTK tolerance" moves by ~0.01% between runs; Tessera's answers do not.
//
// Asserted (tolerances):
//  * Tessera's tet contains the point: VTK's own weights in that tet are all
//    >= -1e-10 (rounding of VTK's Cramer solve; the worst is printed).
//  * Values: Tessera's value equals VTK's interpolation in the same tet
//    within 1e-9 of the field's range at every point both call inside; both
//    sides are double barycentric interpolation, so the differences are
//    rounding (~1e-15 of the range in practice, printed).
//  * Location: where FindCell returns another tet, either the point lies on
//    their shared face/edge (VTK's weights >= -1e-9 in its tet and Tessera's
//    smallest weight from tsr_tetmesh_locate_point |w| <= 1e-9: a tie, and
//    the two values agree within 1e-9 of the range by continuity), or VTK's
//    tet does not contain it (a weight in [-1e-3, -1e-9): VTK's tolerance;
//    counted and printed, its extrapolated value reported, not asserted).
//  * Inside/outside: Tessera inside but VTK outside only within 1e-9 of a
//    face; VTK inside but Tessera outside only within VTK's 1e-3 band, and
//    then no candidate tet of the locator's bin contains the point (every one
//    has a VTK weight < 1e-10).
//  * Neighbours: for every tet and face, GetCellNeighbors on the face's three
//    points gives no cell exactly where Tessera's opposite[] is TSR_BOUNDARY,
//    and else the tet of opposite[], whose half-face has the same vertices
//    and links back. The boundary triangles (sorted triples) equal both VTK's
//    faces without neighbour and vtkDataSetSurfaceFilter's triangles, and
//    each Tessera boundary triangle faces away from its tet.
//  * Per-tet gradients equal vtkTetra::Derivatives within 1e-9 of max |g|
//    (both exact for the linear interpolant, in double), and Tessera's
//    located tets and values are bit-identical with 1 thread and the pool.
// Besides the uniform points, 5% of the points lie on random faces of random
// tets (interior and boundary), so ties are exercised.
#include <tessera.h>

#include "compare_common.hpp"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkDoubleArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

using Tri = std::array<uint32_t, 3>;
// Tessera's half-face order: face f is opposite local vertex f.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {1, 0, 2}};
constexpr int kSkip = 77; // ctest SKIP_RETURN_CODE

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Tri sorted(Tri t) {
    std::sort(t.begin(), t.end());
    return t;
}

// A tet mesh as VTK holds it and as handed to Tessera.
struct Case {
    std::string name;
    vtkSmartPointer<vtkUnstructuredGrid> ug;
    std::vector<double> points; // 3 per vertex
    std::vector<uint32_t> tets; // 4 per tet, VTK's order
    std::vector<double> field;  // per vertex
    double range = 0.0;         // max - min of the field
};

// Copies a tet grid's points, cells and point array `name` (as double).
Case extract(const std::string& label, vtkUnstructuredGrid* ug, const char* name) {
    Case c;
    c.name = label;
    c.ug = ug;
    const vtkIdType np = ug->GetNumberOfPoints(), nc = ug->GetNumberOfCells();
    c.points.resize(3 * static_cast<size_t>(np));
    for (vtkIdType i = 0; i < np; ++i) {
        ug->GetPoint(i, &c.points[3 * static_cast<size_t>(i)]);
    }
    size_t non_tets = 0;
    c.tets.resize(4 * static_cast<size_t>(nc));
    for (vtkIdType i = 0; i < nc; ++i) {
        vtkIdType n = 0;
        const vtkIdType* ids = nullptr;
        ug->GetCellPoints(i, n, ids);
        if (ug->GetCellType(i) != VTK_TETRA || n != 4) {
            ++non_tets;
            continue;
        }
        for (int k = 0; k < 4; ++k) c.tets[4 * static_cast<size_t>(i) + k] = static_cast<uint32_t>(ids[k]);
    }
    std::printf("%s: %lld points, %lld cells, %zu not VTK_TETRA\n", label.c_str(), static_cast<long long>(np),
                static_cast<long long>(nc), non_tets);
    expect(non_tets == 0, "every cell of the triangulated grid is a VTK_TETRA");
    vtkDataArray* a = ug->GetPointData()->GetArray(name);
    if (a == nullptr || a->GetNumberOfComponents() != 1) {
        std::fprintf(stderr, "%s: no scalar point array '%s'\n", label.c_str(), name);
        std::exit(1);
    }
    c.field.resize(static_cast<size_t>(np));
    for (vtkIdType i = 0; i < np; ++i) c.field[static_cast<size_t>(i)] = a->GetTuple1(i);
    const auto mm = std::minmax_element(c.field.begin(), c.field.end());
    c.range = *mm.second - *mm.first;
    std::printf("%s: field '%s' (%s) in [%.9g, %.9g]\n", label.c_str(), name, a->GetDataTypeAsString(), *mm.first,
                *mm.second);
    return c;
}

// tsr_tetmesh_create(fix_orientation = 1) + the field as attribute "f";
// checks that the stored tets are the input tets, flipped ones with local
// vertices 2 and 3 swapped.
tsr_tetmesh* to_tessera(const Case& c, uint32_t& attr) {
    tsr_tetmesh_options o = tsr_tetmesh_options_default();
    o.fix_orientation = 1;
    tsr_tetmesh* mesh = nullptr;
    const auto t0 = std::chrono::steady_clock::now();
    check_status(tsr_tetmesh_create(c.points.data(), c.points.size() / 3, c.tets.data(), c.tets.size() / 4, &o, &mesh),
                 "tsr_tetmesh_create");
    const double t_create = seconds_since(t0);
    check_status(tsr_tetmesh_add_attribute(mesh, "f", c.field.data(), c.field.size(), &attr),
                 "tsr_tetmesh_add_attribute");
    size_t np = 0, nt = 0, flipped = 0;
    check_status(tsr_tetmesh_counts(mesh, &np, &nt, &flipped), "tsr_tetmesh_counts");
    const uint32_t* tets = nullptr;
    check_status(tsr_tetmesh_arrays(mesh, nullptr, &tets, nullptr), "tsr_tetmesh_arrays");
    size_t changed = 0, bad = 0;
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t* s = tets + 4 * t;
        const uint32_t* in = c.tets.data() + 4 * t;
        if (std::equal(s, s + 4, in)) continue;
        ++changed;
        bad += !(s[0] == in[0] && s[1] == in[1] && s[2] == in[3] && s[3] == in[2]);
    }
    std::printf("%s: Tessera mesh of %zu vertices, %zu tets (%zu flipped to positive orientation) in %.3f s\n",
                c.name.c_str(), np, nt, flipped, t_create);
    expect(np == c.points.size() / 3 && nt == c.tets.size() / 4, "Tessera keeps every vertex and tet");
    expect(changed == flipped && bad == 0, "stored tets are the input's, flipped ones with vertices 2 and 3 swapped");
    return mesh;
}

// The smallest of n barycentric weights.
double min_weight(const double* w, int n) { return *std::min_element(w, w + n); }

// (a) Location and interpolation at n random points: uniform in the bounding
// box grown by 5% per side, and 5% on random faces of random tets.
void compare_location(const Case& c, const tsr_tetmesh* mesh, uint32_t attr, size_t n, uint64_t seed) {
    std::printf("\n-- (a) %s: location and interpolation at %zu points\n", c.name.c_str(), n);
    double b[6];
    c.ug->GetBounds(b);
    const size_t n_face = n / 20, nt = c.tets.size() / 4;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> q(3 * n);
    for (size_t i = 0; i < n - n_face; ++i) {
        for (int a = 0; a < 3; ++a) {
            const double e = b[2 * a + 1] - b[2 * a];
            q[3 * i + a] = b[2 * a] - 0.05 * e + 1.1 * e * unit(rng);
        }
    }
    for (size_t i = n - n_face; i < n; ++i) {
        const size_t t = static_cast<size_t>(rng() % nt);
        const int f = static_cast<int>(rng() % 4);
        double u = unit(rng), v = unit(rng);
        if (u + v > 1.0) {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        const double w[3] = {1.0 - u - v, u, v};
        for (int a = 0; a < 3; ++a) {
            double x = 0.0;
            for (int k = 0; k < 3; ++k) x += w[k] * c.points[3 * c.tets[4 * t + kFace[f][k]] + a];
            q[3 * i + a] = x;
        }
    }

    // Tessera.
    std::vector<uint32_t> tsr_tet(n);
    std::vector<double> tsr_val(n);
    auto t0 = std::chrono::steady_clock::now();
    check_status(tsr_tetmesh_interpolate(mesh, attr, q.data(), n, std::nan(""), tsr_tet.data(), tsr_val.data()),
                 "tsr_tetmesh_interpolate");
    const double t_tsr = seconds_since(t0);
    const uint32_t threads = tsr_get_num_threads();
    {
        // Deterministic whatever the thread count: 1 thread, bit for bit.
        std::vector<uint32_t> tet1(n);
        std::vector<double> val1(n);
        check_status(tsr_set_num_threads(1), "tsr_set_num_threads(1)");
        check_status(tsr_tetmesh_interpolate(mesh, attr, q.data(), n, std::nan(""), tet1.data(), val1.data()),
                     "tsr_tetmesh_interpolate");
        check_status(tsr_set_num_threads(0), "tsr_set_num_threads(0)");
        expect(tet1 == tsr_tet && std::memcmp(val1.data(), tsr_val.data(), n * sizeof(double)) == 0,
               "Tessera's tets and values with 1 thread equal those with the default pool, bit for bit");
    }

    // VTK: FindCell's cell and weights, and the value from those weights.
    t0 = std::chrono::steady_clock::now();
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(c.ug);
    locator->BuildLocator();
    const double t_build = seconds_since(t0);
    std::vector<vtkIdType> vtk_cell(n);
    std::vector<double> vtk_val(n, 0.0), vtk_minw(n, 0.0);
    vtkNew<vtkGenericCell> cell;
    t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < n; ++i) {
        double pc[3], w[4];
        const vtkIdType id = locator->FindCell(&q[3 * i], 0.0, cell, pc, w);
        vtk_cell[i] = id;
        if (id < 0) continue;
        double v = 0.0;
        for (int k = 0; k < 4; ++k) v += w[k] * c.field[static_cast<size_t>(cell->GetPointId(k))];
        vtk_val[i] = v;
        vtk_minw[i] = min_weight(w, 4);
    }
    const double t_vtk = seconds_since(t0);

    // VTK's weights (and value) in the tet Tessera found.
    auto vtk_in = [&](size_t t, const double* p, double& value) {
        c.ug->GetCell(static_cast<vtkIdType>(t), cell);
        double pc[3], w[4], d2 = 0.0;
        int sub = 0;
        cell->EvaluatePosition(p, nullptr, sub, pc, d2, w);
        value = 0.0;
        for (int k = 0; k < 4; ++k) value += w[k] * c.field[static_cast<size_t>(cell->GetPointId(k))];
        return min_weight(w, 4);
    };
    // Tessera's own weights in its tet (the walk from the hint stays there).
    auto tsr_weights = [&](size_t i, uint32_t hint, double w[4]) {
        uint32_t t = TSR_NO_TET;
        check_status(tsr_tetmesh_locate_point(mesh, &q[3 * i], hint, &t, w), "tsr_tetmesh_locate_point");
        return t;
    };

    size_t both_in = 0, both_out = 0, same = 0, ties = 0, vtk_tol = 0, tsr_only = 0, vtk_only = 0;
    size_t bad_contain = 0, bad_value = 0, bad_tie = 0, bad_tsr_only = 0, bad_vtk_only = 0, outside_not_nan = 0;
    size_t uniform_in = 0;
    double worst_contain = 0.0, max_rel = 0.0, max_tie_rel = 0.0, max_tie_w = 0.0, max_tol_rel = 0.0;
    double worst_vtk_w = 0.0, worst_vtk_only_w = -1.0, max_tsr_only_w = 0.0;
    vtkNew<vtkIdList> cands;
    for (size_t i = 0; i < n; ++i) {
        const double* p = &q[3 * i];
        const bool a = tsr_tet[i] != TSR_NO_TET, v = vtk_cell[i] >= 0;
        uniform_in += a && i < n - n_face;
        if (!a) {
            outside_not_nan += !std::isnan(tsr_val[i]);
        }
        if (a) {
            double val_in = 0.0;
            const double mw = vtk_in(tsr_tet[i], p, val_in);
            worst_contain = std::min(worst_contain, mw);
            bad_contain += mw < -1e-10;
            const double rel = std::fabs(tsr_val[i] - val_in) / c.range;
            max_rel = std::max(max_rel, rel);
            bad_value += rel > 1e-9;
        }
        if (a && v) {
            ++both_in;
            if (static_cast<vtkIdType>(tsr_tet[i]) == vtk_cell[i]) {
                ++same;
            } else if (vtk_minw[i] >= -1e-9) {
                ++ties;
                double w[4];
                const uint32_t t = tsr_weights(i, tsr_tet[i], w);
                double wmin = 1.0;
                for (double x : w) wmin = std::min(wmin, std::fabs(x));
                max_tie_w = std::max(max_tie_w, wmin);
                const double rel = std::fabs(tsr_val[i] - vtk_val[i]) / c.range;
                max_tie_rel = std::max(max_tie_rel, rel);
                bad_tie += t != tsr_tet[i] || wmin > 1e-9 || rel > 1e-9;
            } else {
                ++vtk_tol;
                worst_vtk_w = std::min(worst_vtk_w, vtk_minw[i]);
                max_tol_rel = std::max(max_tol_rel, std::fabs(tsr_val[i] - vtk_val[i]) / c.range);
            }
        } else if (a) {
            ++tsr_only;
            double w[4];
            tsr_weights(i, tsr_tet[i], w);
            const double wmin = min_weight(w, 4);
            max_tsr_only_w = std::max(max_tsr_only_w, wmin);
            bad_tsr_only += wmin > 1e-9;
        } else if (v) {
            ++vtk_only;
            // No tet of the point's bin may contain it beyond rounding.
            const double box[6] = {p[0], p[0], p[1], p[1], p[2], p[2]};
            locator->FindCellsWithinBounds(const_cast<double*>(box), cands);
            double deepest = -1.0;
            for (vtkIdType k = 0; k < cands->GetNumberOfIds(); ++k) {
                double unused = 0.0;
                deepest = std::max(deepest, vtk_in(static_cast<size_t>(cands->GetId(k)), p, unused));
            }
            worst_vtk_only_w = std::max(worst_vtk_only_w, deepest);
            bad_vtk_only += deepest >= 1e-10 || vtk_minw[i] < -1e-3 - 1e-12;
        } else {
            ++both_out;
        }
    }
    worst_vtk_w = std::min(worst_vtk_w, 0.0);
    std::printf("inside: both %zu, neither %zu, only Tessera %zu, only VTK %zu (uniform points inside: %zu of %zu)\n",
                both_in, both_out, tsr_only, vtk_only, uniform_in, n - n_face);
    std::printf("tets: same %zu, face/edge ties %zu (max Tessera min |w| %.3g, max |dvalue|/range %.3g), "
                "VTK tolerance (its tet does not contain the point, weight down to %.3g) %zu "
                "(its extrapolated value differs by up to %.3g of the range)\n",
                same, ties, max_tie_w, max_tie_rel, worst_vtk_w, vtk_tol, max_tol_rel);
    std::printf("values: max |tessera - vtk in the same tet| / range = %.3g (range %.6g); "
                "smallest VTK weight in Tessera's tets %.3g\n",
                max_rel, c.range, worst_contain);
    std::printf("only-Tessera points: largest min weight %.3g; only-VTK points: deepest candidate weight %.3g\n",
                max_tsr_only_w, worst_vtk_only_w);
    std::printf("timing (informational): Tessera tsr_tetmesh_interpolate %.3f s (%u threads, index built on first "
                "call); VTK BuildLocator %.3f s + FindCell/weights %.3f s (1 thread)\n",
                t_tsr, threads, t_build, t_vtk);
    expect(bad_contain == 0, "Tessera's tet contains each point it locates (VTK's weights >= -1e-10)");
    expect(bad_value == 0, "values agree with VTK's in the same tet within 1e-9 of the range");
    expect(bad_tie == 0, "where the tets differ but both contain the point: |w| <= 1e-9, values within 1e-9");
    expect(bad_tsr_only == 0, "points only Tessera finds lie within 1e-9 of a face");
    expect(bad_vtk_only == 0, "points only VTK finds are in its 1e-3 band and in no tet (weights < 1e-10)");
    expect(outside_not_nan == 0, "outside points get outside_value");
    expect(ties > 0 && same > n / 2, "most points agree and the face points give ties");
}

// (b) Neighbours and boundary against BuildLinks + GetCellNeighbors and
// vtkDataSetSurfaceFilter.
void compare_neighbours(const Case& c, const tsr_tetmesh* mesh) {
    std::printf("\n-- (b) %s: neighbours and boundary\n", c.name.c_str());
    const size_t nt = c.tets.size() / 4;
    const uint32_t *tets = nullptr, *opp = nullptr;
    const double* pts = nullptr;
    check_status(tsr_tetmesh_arrays(mesh, &pts, &tets, &opp), "tsr_tetmesh_arrays");
    auto face = [&](size_t h) {
        const uint32_t* t = tets + 4 * (h / 4);
        return sorted({t[kFace[h % 4][0]], t[kFace[h % 4][1]], t[kFace[h % 4][2]]});
    };
    auto t0 = std::chrono::steady_clock::now();
    c.ug->BuildLinks();
    vtkNew<vtkIdList> ids, nbrs;
    ids->SetNumberOfIds(3);
    size_t interior = 0, boundary = 0, mismatch = 0, vtk_multi = 0;
    std::vector<Tri> vtk_free;
    for (size_t t = 0; t < nt; ++t) {
        for (size_t f = 0; f < 4; ++f) {
            const size_t h = 4 * t + f;
            const Tri tri = face(h);
            for (int k = 0; k < 3; ++k) ids->SetId(k, tri[k]);
            c.ug->GetCellNeighbors(static_cast<vtkIdType>(t), ids, nbrs);
            const vtkIdType nn = nbrs->GetNumberOfIds();
            vtk_multi += nn > 1;
            if (nn == 0) {
                ++boundary;
                vtk_free.push_back(tri);
                mismatch += opp[h] != TSR_BOUNDARY;
            } else {
                ++interior;
                const uint32_t g = opp[h];
                mismatch += nn != 1 || g == TSR_BOUNDARY || g / 4 != static_cast<uint32_t>(nbrs->GetId(0)) ||
                            opp[g] != h || face(g) != tri;
            }
        }
    }
    const double t_vtk = seconds_since(t0);
    std::printf("half-faces: %zu interior, %zu boundary (VTK); %zu disagree with Tessera; %zu faces with more than "
                "one VTK neighbour (VTK BuildLinks + GetCellNeighbors %.2f s)\n",
                interior, boundary, mismatch, vtk_multi, t_vtk);
    expect(mismatch == 0 && vtk_multi == 0, "opposite[] matches GetCellNeighbors on every face of every tet");

    // Boundary triangles: Tessera's, VTK's unmatched faces, vtkDataSetSurfaceFilter's.
    size_t count = 0;
    check_status(tsr_tetmesh_boundary_triangles(mesh, nullptr, 0, &count), "tsr_tetmesh_boundary_triangles(count)");
    std::vector<uint32_t> tri(3 * count), hf(count);
    size_t count2 = 0, count3 = 0;
    check_status(tsr_tetmesh_boundary_triangles(mesh, tri.data(), count, &count2), "tsr_tetmesh_boundary_triangles");
    check_status(tsr_tetmesh_boundary_faces(mesh, hf.data(), count, &count3), "tsr_tetmesh_boundary_faces");
    std::vector<Tri> tsr_free(count);
    size_t inward = 0;
    for (size_t i = 0; i < count; ++i) {
        const uint32_t a = tri[3 * i], b = tri[3 * i + 1], d = tri[3 * i + 2];
        tsr_free[i] = sorted({a, b, d});
        // Counter-clockwise from outside: the tet's fourth vertex is below.
        const uint32_t v = tets[4 * (hf[i] / 4) + hf[i] % 4];
        double e[3][3];
        for (int k = 0; k < 3; ++k) {
            e[0][k] = pts[3 * b + k] - pts[3 * a + k];
            e[1][k] = pts[3 * d + k] - pts[3 * a + k];
            e[2][k] = pts[3 * v + k] - pts[3 * a + k];
        }
        const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                           e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                           e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
        inward += !(det < 0.0);
        inward += face(hf[i]) != tsr_free[i];
    }
    std::sort(tsr_free.begin(), tsr_free.end());
    std::sort(vtk_free.begin(), vtk_free.end());
    vtkNew<vtkDataSetSurfaceFilter> surface;
    surface->SetInputData(c.ug);
    surface->PassThroughPointIdsOn();
    surface->Update();
    vtkPolyData* poly = surface->GetOutput();
    vtkDataArray* orig = poly->GetPointData()->GetArray(surface->GetOriginalPointIdsName());
    std::vector<Tri> vtk_surf;
    size_t non_tri = 0;
    {
        vtkCellArray* polys = poly->GetPolys();
        vtkIdType n = 0;
        const vtkIdType* p = nullptr;
        for (polys->InitTraversal(); polys->GetNextCell(n, p);) {
            if (n != 3 || orig == nullptr) {
                ++non_tri;
                continue;
            }
            vtk_surf.push_back(sorted({static_cast<uint32_t>(orig->GetTuple1(p[0])),
                                       static_cast<uint32_t>(orig->GetTuple1(p[1])),
                                       static_cast<uint32_t>(orig->GetTuple1(p[2]))}));
        }
    }
    std::sort(vtk_surf.begin(), vtk_surf.end());
    std::printf("boundary triangles: Tessera %zu, VTK faces without neighbour %zu, vtkDataSetSurfaceFilter %zu "
                "(+%zu non-triangles)\n",
                count, vtk_free.size(), vtk_surf.size(), non_tri);
    expect(count2 == count && count3 == count, "boundary count query, triangles and half-faces agree");
    expect(tsr_free == vtk_free, "boundary triangles = VTK's faces without neighbour (sorted triples)");
    expect(tsr_free == vtk_surf && non_tri == 0, "boundary triangles = vtkDataSetSurfaceFilter's triangles");
    expect(inward == 0, "Tessera's boundary triangles are its half-faces, counter-clockwise seen from outside");
}

// Per-tet gradients (tsr_tetmesh_gradients, per_vertex = 0) against
// vtkTetra::Derivatives in the same cell: both are the exact gradient of the
// linear interpolant in double (Tessera by cross products, VTK by inverting
// the Jacobian), so they agree to rounding: within 1e-9 of the largest |g|.
void compare_gradients(const Case& c, const tsr_tetmesh* mesh, uint32_t attr) {
    const size_t nt = c.tets.size() / 4;
    std::vector<double> g(3 * nt);
    check_status(tsr_tetmesh_gradients(mesh, attr, 0, g.data()), "tsr_tetmesh_gradients");
    vtkNew<vtkGenericCell> cell;
    double max_diff = 0.0, max_g = 0.0;
    for (size_t t = 0; t < nt; ++t) {
        c.ug->GetCell(static_cast<vtkIdType>(t), cell);
        double vals[4], pc[3] = {0.25, 0.25, 0.25}, d[3];
        for (int k = 0; k < 4; ++k) vals[k] = c.field[static_cast<size_t>(cell->GetPointId(k))];
        cell->Derivatives(0, pc, vals, 1, d);
        for (int a = 0; a < 3; ++a) {
            max_diff = std::max(max_diff, std::fabs(g[3 * t + a] - d[a]));
            max_g = std::max(max_g, std::fabs(d[a]));
        }
    }
    std::printf("per-tet gradients: max |tessera - vtkTetra::Derivatives| = %.3g, max |g| = %.4g (ratio %.3g)\n",
                max_diff, max_g, max_diff / max_g);
    expect(max_diff <= 1e-9 * max_g, "per-tet gradients agree with vtkTetra::Derivatives within 1e-9 of max |g|");
}

// Marschner-Lobb on [-1, 1]^3 (f_M = 6, alpha = 1/4), in [0, 1].
double marschner_lobb(double x, double y, double z) {
    const double pi = std::acos(-1.0), alpha = 0.25, fm = 6.0;
    const double r = std::sqrt(x * x + y * y);
    return (1.0 - std::sin(pi * z / 2.0) + alpha * (1.0 + std::cos(2.0 * pi * fm * std::cos(pi * r / 2.0)))) /
           (2.0 * (1.0 + alpha));
}

// An n^3 image with a non-trivial origin and spacing carrying Marschner-Lobb
// (double), split into tets by vtkDataSetTriangleFilter.
vtkSmartPointer<vtkUnstructuredGrid> triangulated_image(int n) {
    const double origin[3] = {-1.25, 0.5, 2.0}, spacing[3] = {0.041, 0.033, 0.027};
    vtkNew<vtkImageData> image;
    image->SetDimensions(n, n, n);
    image->SetOrigin(origin[0], origin[1], origin[2]);
    image->SetSpacing(spacing[0], spacing[1], spacing[2]);
    vtkNew<vtkDoubleArray> f;
    f->SetName("f");
    f->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
    for (int k = 0; k < n; ++k) {
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                auto u = [&](int m) { return -1.0 + 2.0 * m / (n - 1); };
                f->SetValue(i + n * (j + static_cast<vtkIdType>(n) * k), marschner_lobb(u(i), u(j), u(k)));
            }
        }
    }
    image->GetPointData()->SetScalars(f);
    vtkNew<vtkDataSetTriangleFilter> tri;
    tri->SetInputData(image);
    tri->Update();
    vtkSmartPointer<vtkUnstructuredGrid> ug = tri->GetOutput();
    std::printf("image %d^3, origin (%g, %g, %g), spacing (%g, %g, %g) -> vtkDataSetTriangleFilter\n", n, origin[0],
                origin[1], origin[2], spacing[0], spacing[1], spacing[2]);
    return ug;
}

int run_grid() {
    {
        Case c = extract("grid 64^3", triangulated_image(64), "f");
        uint32_t attr = 0;
        tsr_tetmesh* mesh = to_tessera(c, attr);
        compare_location(c, mesh, attr, 1000000, 0x7e75eed1ULL);
        tsr_tetmesh_free(mesh);
    }
    {
        std::printf("\n");
        Case c = extract("grid 24^3", triangulated_image(24), "f");
        uint32_t attr = 0;
        tsr_tetmesh* mesh = to_tessera(c, attr);
        compare_neighbours(c, mesh);
        compare_gradients(c, mesh, attr);
        tsr_tetmesh_free(mesh);
    }
    return 0;
}

bool exists(const std::string& p) {
    struct stat st;
    return stat(p.c_str(), &st) == 0;
}

int run_fire() {
    const std::string rel = "/usr/share/doc/mayavi2/examples/mayavi/data/fire_ug.vtu";
    std::string path = rel;
    if (const char* root = std::getenv("TSR_REAL_DATA_ROOT")) {
        path = std::string(root) + rel;
        if (!exists(path)) {
            std::printf("FAIL: %s missing under TSR_REAL_DATA_ROOT\n", path.c_str());
            return 1;
        }
    } else if (!exists(path)) {
        std::printf("skipped: %s not found (install Debian's mayavi2 package, or run ./scripts/test)\n", rel.c_str());
        return kSkip;
    }
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkUnstructuredGrid* in = reader->GetOutput();
    std::map<int, size_t> types;
    for (vtkIdType i = 0; i < in->GetNumberOfCells(); ++i) ++types[in->GetCellType(i)];
    double b[6];
    in->GetBounds(b);
    std::printf("%s: %lld points (%s), %lld cells, bounds [%g, %g] x [%g, %g] x [%g, %g]; cell types:",
                path.c_str(), static_cast<long long>(in->GetNumberOfPoints()),
                in->GetPoints()->GetData()->GetDataTypeAsString(), static_cast<long long>(in->GetNumberOfCells()),
                b[0], b[1], b[2], b[3], b[4], b[5]);
    for (const auto& t : types) std::printf(" %zu %s (type %d)", t.second, vtkCellTypes::GetClassNameFromTypeId(t.first), t.first);
    std::printf("\npoint arrays:");
    for (int i = 0; i < in->GetPointData()->GetNumberOfArrays(); ++i) {
        vtkDataArray* a = in->GetPointData()->GetArray(i);
        std::printf(" %s (%s x%d)", a->GetName(), a->GetDataTypeAsString(), a->GetNumberOfComponents());
    }
    std::printf("\n");
    vtkNew<vtkDataSetTriangleFilter> tri;
    tri->SetInputData(in);
    tri->Update();
    Case c = extract("fire_ug", tri->GetOutput(), "t");
    uint32_t attr = 0;
    tsr_tetmesh* mesh = to_tessera(c, attr);

    // What the domain is: volume against the bounding box, boundary
    // triangles off the box's planes (holes, obstacles or unmatched faces).
    const double* p = nullptr;
    const uint32_t* tets = nullptr;
    check_status(tsr_tetmesh_arrays(mesh, &p, &tets, nullptr), "tsr_tetmesh_arrays");
    double volume = 0.0, min_volume = 1e300;
    for (size_t t = 0; t < c.tets.size() / 4; ++t) {
        const uint32_t* v = tets + 4 * t;
        double e[3][3];
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) e[r][k] = p[3 * v[r + 1] + k] - p[3 * v[0] + k];
        const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                           e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                           e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
        volume += det / 6.0;
        min_volume = std::min(min_volume, det / 6.0);
    }
    size_t nb = 0;
    check_status(tsr_tetmesh_boundary_triangles(mesh, nullptr, 0, &nb), "tsr_tetmesh_boundary_triangles(count)");
    std::vector<uint32_t> bt(3 * nb);
    check_status(tsr_tetmesh_boundary_triangles(mesh, bt.data(), nb, &nb), "tsr_tetmesh_boundary_triangles");
    size_t off_box = 0;
    for (size_t i = 0; i < nb; ++i) {
        bool on = false;
        for (int a = 0; a < 3 && !on; ++a) {
            for (int s = 0; s < 2 && !on; ++s) {
                on = p[3 * bt[3 * i] + a] == b[2 * a + s] && p[3 * bt[3 * i + 1] + a] == b[2 * a + s] &&
                     p[3 * bt[3 * i + 2] + a] == b[2 * a + s];
            }
        }
        off_box += !on;
    }
    // A boundary triangle with mesh just outside it is an unmatched interior
    // face (a non-conforming interface); probe 1e-7 of the diagonal outward.
    const double diag = std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                                  (b[5] - b[4]) * (b[5] - b[4]));
    std::vector<double> probe;
    for (size_t i = 0; i < nb; ++i) {
        const double* x[3] = {p + 3 * bt[3 * i], p + 3 * bt[3 * i + 1], p + 3 * bt[3 * i + 2]};
        double u[3], v[3], nrm[3];
        for (int k = 0; k < 3; ++k) {
            u[k] = x[1][k] - x[0][k];
            v[k] = x[2][k] - x[0][k];
        }
        nrm[0] = u[1] * v[2] - u[2] * v[1];
        nrm[1] = u[2] * v[0] - u[0] * v[2];
        nrm[2] = u[0] * v[1] - u[1] * v[0];
        const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        for (int k = 0; k < 3; ++k) probe.push_back((x[0][k] + x[1][k] + x[2][k]) / 3.0 + 1e-7 * diag * nrm[k] / len);
    }
    std::vector<uint32_t> probe_tet(nb);
    check_status(tsr_tetmesh_locate(mesh, probe.data(), nb, probe_tet.data()), "tsr_tetmesh_locate");
    const size_t cracks = nb - static_cast<size_t>(std::count(probe_tet.begin(), probe_tet.end(), TSR_NO_TET));
    const double box = (b[1] - b[0]) * (b[3] - b[2]) * (b[5] - b[4]);
    std::printf("fire_ug: tet volume %.9g of the bounding box's %.9g (%.4f%%), smallest tet %.3g; %zu boundary "
                "triangles, %zu of them off the box's faces -> %s; %zu boundary triangles have mesh just outside "
                "them -> %s\n",
                volume, box, 100.0 * volume / box, min_volume, nb, off_box,
                off_box == 0 ? "the domain is its box (convex)" : "the domain is not its bounding box (not convex)",
                cracks, cracks == 0 ? "conforming (every unmatched face is true boundary)" : "non-conforming");

    compare_location(c, mesh, attr, 1000000, 0xf17eULL);
    compare_neighbours(c, mesh);
    compare_gradients(c, mesh, attr);
    tsr_tetmesh_free(mesh);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    const std::string what = argc > 1 ? argv[1] : "";
    if (what != "grid" && what != "fire") {
        std::fprintf(stderr, "usage: %s grid|fire\n", argv[0]);
        return 2;
    }
    std::printf("Tessera %s vs VTK vtkUnstructuredGrid (VTK_TETRA) + vtkStaticCellLocator + vtkTetra\n",
                tsr_version_string());
    const int rc = what == "grid" ? run_grid() : run_fire();
    if (rc != 0) return rc;
    std::printf("\n%s: %d failure(s)\n", failures ? "FAILED" : "PASSED", failures);
    return failures ? 1 : 0;
}
