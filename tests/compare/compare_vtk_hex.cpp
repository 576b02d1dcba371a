// MLCS hexahedral subdivision through VTK 9.1: a creased L-shaped block
// (hex_l_block(4, 2, 2), feature angle 60 degrees: its box edges and the
// re-entrant edge are creases) and a ring of 5 hexes around an extraordinary
// edge (hex_ring(5, 2)) are subdivided 1 and 2 levels through the C API and
// written with tsr_hexmesh_write_vtk; VTK's vtkUnstructuredGridReader reads
// them back and
//
// - the cell count is 8^k times the input's and the point count Tessera's;
//   every cell is a VTK_HEXAHEDRON;
// - vtkMeshQuality's hex Jacobian (Verdict: the minimum of the corner
//   triple products and the Jacobian at the centre, unnormalised) is positive
//   for every cell, and its minimum over the mesh is at most Tessera's
//   minimum corner Jacobian (Verdict's corner products are the same ones; it
//   adds the centre), to 1e-12 relative;
// - vtkDataSetSurfaceFilter's boundary quads equal Tessera's boundary
//   (tsr_hexmesh_boundary) as sets of quads, each a set of 4 corner points,
//   to 1e-12 absolute (the file carries shortest round-trip doubles, so
//   VTK reads Tessera's points bit for bit; 1e-12 is the bound);
//   numbering plays no part.
//
//   compare_vtk_hex <scratch directory>
#include "compare_common.hpp"

#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDoubleArray.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>

#include <string>

namespace {

using P = std::array<double, 3>;
using Quad = std::array<P, 4>;

// A quad's corners in lexicographic order: the quad as a point set.
Quad canonical(Quad q) {
    std::sort(q.begin(), q.end());
    return q;
}

double distance(const Quad& a, const Quad& b) {
    double d = 0.0;
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 3; ++k) d = std::max(d, std::fabs(a[c][k] - b[c][k]));
    return d;
}

std::vector<Quad> tessera_boundary(const tsr_hexmesh* mesh) {
    tsr_surface* s = nullptr;
    check_status(tsr_hexmesh_boundary(mesh, &s), "tsr_hexmesh_boundary");
    size_t nf = 0;
    const double* p = nullptr;
    const size_t* off = nullptr;
    const uint32_t* idx = nullptr;
    check_status(tsr_surface_counts(s, nullptr, &nf, nullptr), "tsr_surface_counts");
    check_status(tsr_surface_arrays(s, &p, &off, &idx, nullptr), "tsr_surface_arrays");
    std::vector<Quad> quads;
    for (size_t f = 0; f < nf; ++f) {
        if (off[f + 1] - off[f] != 4) {
            std::fprintf(stderr, "Tessera boundary face %zu is not a quad\n", f);
            std::exit(1);
        }
        Quad q;
        for (int c = 0; c < 4; ++c) {
            const uint32_t v = idx[off[f] + c];
            q[c] = {p[3 * v], p[3 * v + 1], p[3 * v + 2]};
        }
        quads.push_back(canonical(q));
    }
    tsr_surface_free(s);
    return quads;
}

// The largest distance from a VTK quad to its match among Tessera's (each
// used once); +inf when some quad has no match within `tol`.
double match_boundaries(std::vector<Quad> a, std::vector<Quad> b, double tol) {
    if (a.size() != b.size()) return INFINITY;
    std::sort(b.begin(), b.end());
    std::vector<char> used(b.size(), 0);
    double worst = 0.0;
    for (const Quad& q : a) {
        // Candidates: first corners within tol in x (b is sorted by first corner).
        Quad lo;
        lo.fill({-INFINITY, -INFINITY, -INFINITY});
        lo[0][0] = q[0][0] - tol;
        size_t best = b.size();
        double bd = INFINITY;
        for (auto it = std::lower_bound(b.begin(), b.end(), lo); it != b.end() && (*it)[0][0] <= q[0][0] + tol;
             ++it) {
            const size_t i = static_cast<size_t>(it - b.begin());
            const double d = distance(q, *it);
            if (!used[i] && d < bd) {
                bd = d;
                best = i;
            }
        }
        if (best == b.size() || bd > tol) return INFINITY;
        used[best] = 1;
        worst = std::max(worst, bd);
    }
    return worst;
}

void compare(const char* label, tsr_hexmesh* base, uint32_t levels, const tsr_mlcs_options& options,
             const std::string& dir) {
    tsr_hexmesh* mesh = nullptr;
    check_status(tsr_hexmesh_subdivide(base, levels, nullptr, &options, &mesh), "tsr_hexmesh_subdivide");
    size_t in_hexes = 0, nv = 0, nh = 0;
    double tsr_min = 0.0;
    check_status(tsr_hexmesh_counts(base, nullptr, &in_hexes), "tsr_hexmesh_counts");
    check_status(tsr_hexmesh_counts(mesh, &nv, &nh), "tsr_hexmesh_counts");
    check_status(tsr_hexmesh_min_jacobian(mesh, &tsr_min), "tsr_hexmesh_min_jacobian");
    const std::string path = dir + "/" + label + "_" + std::to_string(levels) + ".vtk";
    check_status(tsr_hexmesh_write_vtk(mesh, path.c_str()), "tsr_hexmesh_write_vtk");

    vtkNew<vtkUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkUnstructuredGrid* ug = reader->GetOutput();
    std::printf("%s, %u level(s): %zu -> %lld cells, %lld points\n", label, levels, in_hexes,
                static_cast<long long>(ug->GetNumberOfCells()), static_cast<long long>(ug->GetNumberOfPoints()));
    const size_t want = in_hexes << (3 * levels);
    expect(static_cast<size_t>(ug->GetNumberOfCells()) == want && nh == want, "cells = 8^k x input hexes");
    expect(static_cast<size_t>(ug->GetNumberOfPoints()) == nv, "points = Tessera's vertex count");
    bool all_hex = true;
    for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c) all_hex = all_hex && ug->GetCellType(c) == VTK_HEXAHEDRON;
    expect(all_hex, "every cell is VTK_HEXAHEDRON");

    vtkNew<vtkMeshQuality> quality;
    quality->SetInputData(ug);
    quality->SetHexQualityMeasureToJacobian();
    quality->Update();
    auto* q = vtkDoubleArray::SafeDownCast(quality->GetOutput()->GetCellData()->GetArray("Quality"));
    double vtk_min = INFINITY;
    for (vtkIdType c = 0; q && c < q->GetNumberOfTuples(); ++c) vtk_min = std::min(vtk_min, q->GetValue(c));
    std::printf("  hex Jacobian: VTK min %.6g, Tessera min corner %.6g\n", vtk_min, tsr_min);
    expect(q && q->GetNumberOfTuples() == ug->GetNumberOfCells() && vtk_min > 0.0,
           "vtkMeshQuality hex Jacobian > 0 for every cell");
    expect(tsr_min > 0.0 && vtk_min <= tsr_min * (1.0 + 1e-12), "VTK's minimum <= Tessera's corner minimum");

    vtkNew<vtkDataSetSurfaceFilter> surface;
    surface->SetInputData(ug);
    surface->Update();
    vtkPolyData* pd = surface->GetOutput();
    std::vector<Quad> vtk_quads;
    bool all_quads = true;
    for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c) {
        vtkIdType n = 0;
        const vtkIdType* ids = nullptr;
        pd->GetCellPoints(c, n, ids);
        if (n != 4) {
            all_quads = false;
            continue;
        }
        Quad quad;
        for (int k = 0; k < 4; ++k) pd->GetPoint(ids[k], quad[k].data());
        vtk_quads.push_back(canonical(quad));
    }
    const std::vector<Quad> tsr_quads = tessera_boundary(mesh);
    const double d = match_boundaries(vtk_quads, tsr_quads, 1e-12);
    std::printf("  boundary: VTK %zu quads, Tessera %zu quads, max corner distance %.3g\n", vtk_quads.size(),
                tsr_quads.size(), d);
    expect(all_quads && d <= 1e-12, "vtkDataSetSurfaceFilter boundary = Tessera's boundary (1e-12)");
    tsr_hexmesh_free(mesh);
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: compare_vtk_hex <scratch directory>\n");
        return 2;
    }
    const std::string dir = argv[1];
    tsr_mlcs_options creased = tsr_mlcs_options_default();
    creased.feature_angle = 60.0;
    tsr_hexmesh* l_block = nullptr;
    tsr_hexmesh* ring = nullptr;
    check_status(tsr_hexmesh_l_block(4, 2, 2, &l_block), "tsr_hexmesh_l_block");
    check_status(tsr_hexmesh_ring(5, 2, &ring), "tsr_hexmesh_ring");
    for (uint32_t levels : {1u, 2u}) {
        compare("l_block", l_block, levels, creased, dir);
        compare("ring", ring, levels, creased, dir);
    }
    tsr_hexmesh_free(l_block);
    tsr_hexmesh_free(ring);
    std::printf("%s\n", failures ? "FAILED" : "all checks passed");
    return failures ? 1 : 0;
}
