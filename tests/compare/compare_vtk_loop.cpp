// Loop subdivision (tsr_subdivide_loop, edge-only boundaries: OpenSubdiv's
// regression default) against VTK 9.1's vtkLoopSubdivisionFilter, whose
// rules are the same (Loop's beta(n); boundary vertices 3/4, 1/8, 1/8,
// valence-2 corners included; boundary edges midpoints), on closed (an
// icosahedron, a triangulated torus) and open (a triangle fan, an open
// strip of the torus) meshes, levels 1-3: the same vertex and face counts,
// the base vertices where they were (VTK keeps their numbers too) and the
// same point sets to 1e-6 of the bounding-box diagonal (VTK writes float
// points). VTK numbers the edge points and triangles its own way; the test
// reports whether the orders agree. VTK has no creases, corners, holes or
// edge-and-corner rule (docs/subdiv-loop.md).
#include <tessera.h>

#include "compare_common.hpp"
#include "loop_meshes.hpp"

#include <vtkCellArray.h>
#include <vtkLoopSubdivisionFilter.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkVersion.h>

#include <string>

using loop_meshes::Tri;

namespace {

// The torus with its last ring of triangles removed: an open strip.
Tri open_strip() {
    Tri t = loop_meshes::torus();
    t.name = "open torus strip";
    t.indices.resize(t.indices.size() - 3 * 2 * 8);
    return t;
}

void compare(const Tri& m, int levels) {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();
    for (int v = 0; v < m.num_vertices(); ++v) pts->InsertNextPoint(&m.positions[static_cast<size_t>(3 * v)]);
    vtkNew<vtkCellArray> polys;
    for (int f = 0; f < m.num_faces(); ++f) {
        const vtkIdType ids[3] = {m.indices[static_cast<size_t>(3 * f)], m.indices[static_cast<size_t>(3 * f + 1)],
                                  m.indices[static_cast<size_t>(3 * f + 2)]};
        polys->InsertNextCell(3, ids);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(pts);
    pd->SetPolys(polys);
    vtkNew<vtkLoopSubdivisionFilter> filter;
    filter->SetInputData(pd);
    filter->SetNumberOfSubdivisions(levels);
    filter->Update();
    vtkPolyData* o = filter->GetOutput();
    std::vector<double> vtk;
    for (vtkIdType i = 0; i < o->GetNumberOfPoints(); ++i) {
        double q[3];
        o->GetPoint(i, q);
        vtk.insert(vtk.end(), {q[0], q[1], q[2]});
    }

    std::vector<size_t> offsets{0};
    for (int f = 0; f < m.num_faces(); ++f) offsets.push_back(offsets.back() + 3);
    std::vector<uint32_t> idx(m.indices.begin(), m.indices.end());
    tsr_surface* s = nullptr;
    check_status(tsr_subdivide_loop(m.positions.data(), static_cast<size_t>(m.num_vertices()), offsets.data(),
                                    static_cast<size_t>(m.num_faces()), idx.data(), nullptr, nullptr,
                                    static_cast<uint32_t>(levels), &s),
                 "tsr_subdivide_loop");
    size_t n_vertices = 0, n_faces = 0, n_indices = 0;
    check_status(tsr_surface_counts(s, &n_vertices, &n_faces, &n_indices), "counts");
    const double* pos = nullptr;
    const size_t* foff = nullptr;
    const uint32_t* fidx = nullptr;
    check_status(tsr_surface_arrays(s, &pos, &foff, &fidx, nullptr), "arrays");
    const std::vector<double> mine(pos, pos + 3 * n_vertices);
    const double diag = loop_meshes::diagonal(m.positions);
    const bool same_counts = n_vertices == vtk.size() / 3 && n_faces == static_cast<size_t>(o->GetNumberOfPolys());
    const double d = loop_meshes::match_distance(mine, vtk);
    double base = 0.0, ordered = 0.0;
    if (same_counts) {
        for (size_t k = 0; k < 3 * static_cast<size_t>(m.num_vertices()); ++k)
            base = std::max(base, std::fabs(mine[k] - vtk[k]));
        for (size_t k = 0; k < mine.size(); ++k) ordered = std::max(ordered, std::fabs(mine[k] - vtk[k]));
    }
    std::printf("%s, level %d: %zu vertices, %zu faces (VTK %zu, %lld); point sets %.2e of the diagonal apart, "
                "base vertices %.2e; VTK numbers the other points %s\n",
                m.name.c_str(), levels, n_vertices, n_faces, vtk.size() / 3,
                static_cast<long long>(o->GetNumberOfPolys()), d / diag, base / diag,
                ordered <= 1e-6 * diag ? "as Tessera does" : "differently");
    expect(same_counts, "same vertex and face counts as VTK");
    expect(same_counts && base <= 1e-6 * diag, "base vertices keep their numbers, within 1e-6 of the diagonal");
    expect(d <= 1e-6 * diag, "same points to 1e-6 of the bounding-box diagonal");
    tsr_surface_free(s);
}

}  // namespace

int main() {
    std::printf("VTK %s\n", vtkVersion::GetVTKVersion());
    const Tri meshes[] = {loop_meshes::icosahedron(), loop_meshes::torus(), loop_meshes::fan(), open_strip()};
    for (const Tri& m : meshes)
        for (int levels = 1; levels <= 3; ++levels) compare(m, levels);
    return failures ? 1 : 0;
}
