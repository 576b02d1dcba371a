// Measures VTK's marching-cubes triangulation of every corner pattern and
// checks Tessera's copy of the measurement (src/contour/vtk_cube_cases.rs).
//
// For each of the 256 above/below patterns of one 2x2x2 image (above 1,
// below 0, iso 0.5, so every crossing is an edge midpoint) it runs
// vtkFlyingEdges3D, vtkMarchingCubes and vtkContourFilter (which delegates
// to vtkSynchronizedTemplates3D), names each triangle corner by the cell
// edge (Tessera's numbering, src/contour/cube_cases.rs) whose midpoint it
// is, and requires the three filters to agree triangle for triangle, in
// order. It also probes the tie rule: a corner exactly at iso counts as
// above (inside) in vtkFlyingEdges3D, which keeps the zero-area triangle.
//
//   probe_vtk_cube_cases            prints the table rows (one per case)
//   probe_vtk_cube_cases FILE.rs    exits 0 when FILE.rs holds exactly
//                                   those rows, 1 with the differences
#include <vtkCellArray.h>
#include <vtkContourFilter.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

// Corner c at (c & 1 ^ c >> 1 & 1, c >> 1 & 1, c >> 2); edges as corner pairs.
const int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                           {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kEdge[12][2] = {{0, 1}, {3, 2}, {4, 5}, {7, 6}, {0, 3}, {1, 2},
                          {4, 7}, {5, 6}, {0, 4}, {1, 5}, {3, 7}, {2, 6}};

int edge_at(const double p[3]) {
    for (int e = 0; e < 12; ++e) {
        double d = 0.0;
        for (int a = 0; a < 3; ++a) {
            d += std::fabs(0.5 * (kCorner[kEdge[e][0]][a] + kCorner[kEdge[e][1]][a]) - p[a]);
        }
        if (d < 1e-6) return e;
    }
    return -1;
}

vtkNew<vtkImageData> cell_image(const float v[8]) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(2, 2, 2);
    vtkNew<vtkFloatArray> a;
    a->SetNumberOfValues(8);
    for (int c = 0; c < 8; ++c) a->SetValue(kCorner[c][0] + 2 * kCorner[c][1] + 4 * kCorner[c][2], v[c]);
    img->GetPointData()->SetScalars(a);
    return img;
}

// Each polygon as its corners' positions.
std::vector<std::vector<std::array<double, 3>>> polygons(vtkPolyData* pd) {
    std::vector<std::vector<std::array<double, 3>>> out;
    vtkCellArray* polys = pd->GetPolys();
    polys->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    while (polys->GetNextCell(n, ids)) {
        std::vector<std::array<double, 3>> poly;
        for (vtkIdType k = 0; k < n; ++k) {
            std::array<double, 3> p{};
            pd->GetPoint(ids[k], p.data());
            poly.push_back(p);
        }
        out.push_back(poly);
    }
    return out;
}

template <class Filter>
std::vector<std::vector<std::array<double, 3>>> contour(vtkImageData* img, double iso) {
    vtkNew<Filter> f;
    f->SetInputData(img);
    f->SetValue(0, iso);
    f->ComputeNormalsOff();
    f->ComputeScalarsOff();
    f->Update();
    return polygons(f->GetOutput());
}

// The table row of one case, e.g. "    /* 5 */ &[[0, 4, 8], [5, 11, 1]],".
std::string row(int c, const std::vector<std::vector<std::array<double, 3>>>& tris) {
    std::string s = "    /* " + std::to_string(c) + " */ &[";
    for (size_t t = 0; t < tris.size(); ++t) {
        s += t ? ", [" : "[";
        for (size_t k = 0; k < tris[t].size(); ++k) {
            s += (k ? ", " : "") + std::to_string(edge_at(tris[t][k].data()));
        }
        s += "]";
    }
    return s + "],";
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> rows;
    int failures = 0;
    for (int c = 0; c < 256; ++c) {
        float v[8];
        for (int k = 0; k < 8; ++k) v[k] = (c >> k & 1) ? 1.0f : 0.0f;
        auto img = cell_image(v);
        const auto fe = contour<vtkFlyingEdges3D>(img, 0.5);
        const auto mc = contour<vtkMarchingCubes>(img, 0.5);
        const auto cf = contour<vtkContourFilter>(img, 0.5);
        for (const auto& t : fe) {
            bool on_edges = t.size() == 3;
            for (const auto& p : t) on_edges = on_edges && edge_at(p.data()) >= 0;
            if (!on_edges) {
                std::fprintf(stderr, "case %d: a polygon not on cell edge midpoints\n", c);
                ++failures;
            }
        }
        if (fe != mc || fe != cf) {
            std::fprintf(stderr, "case %d: the VTK filters disagree\n", c);
            ++failures;
        }
        rows.push_back(row(c, fe));
    }
    // Ties: corner 0 at iso, the rest below, gives flying edges one
    // zero-area triangle at corner 0 (corner 0 is inside); with the rest
    // above, no triangle.
    {
        const float lone[8] = {0.5f, 0, 0, 0, 0, 0, 0, 0};
        const float full[8] = {0.5f, 1, 1, 1, 1, 1, 1, 1};
        auto a = cell_image(lone), b = cell_image(full);
        const auto ta = contour<vtkFlyingEdges3D>(a, 0.5), tb = contour<vtkFlyingEdges3D>(b, 0.5);
        const bool inside = ta.size() == 1 && tb.empty() &&
                            ta[0] == std::vector<std::array<double, 3>>(3, {0.0, 0.0, 0.0});
        std::fprintf(stderr, "tie rule: a sample equal to iso is %s\n",
                     inside ? "inside (>=), zero-area triangles kept" : "NOT inside as expected");
        failures += !inside;
    }
    if (argc < 2) {
        for (const auto& r : rows) std::printf("%s\n", r.c_str());
        return failures ? 1 : 0;
    }
    std::ifstream in(argv[1]);
    if (!in) {
        std::fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    std::vector<std::string> stored;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("    /* ", 0) == 0) stored.push_back(line);
    }
    if (stored.size() != rows.size()) {
        std::fprintf(stderr, "%s: %zu table rows, expected %zu\n", argv[1], stored.size(), rows.size());
        ++failures;
    }
    for (size_t c = 0; c < std::min(stored.size(), rows.size()); ++c) {
        if (stored[c] != rows[c]) {
            std::fprintf(stderr, "%s: case %zu is\n%s\n  VTK measures\n%s\n", argv[1], c,
                         stored[c].c_str(), rows[c].c_str());
            ++failures;
        }
    }
    std::printf("%s: 256 cases %s VTK 9.1's, tie rule %s\n", argv[1],
                failures ? "differ from" : "equal", failures ? "?" : "inside");
    return failures ? 1 : 0;
}
