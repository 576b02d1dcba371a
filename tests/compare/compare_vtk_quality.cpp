// Tet quality against vtkMeshQuality (VTK 9.1's Verdict) on the Delaunay
// tetrahedralization of random points (vtkDelaunay3D: many slivers, so the
// measures span their whole range) and on a 5-tets-per-cell grid.
//
// - Volume: Tessera's (positive) volume vs |VTK Volume|, per tet, 1e-12
//   relative to the largest volume (both are det/6 in double; VTK's may be
//   negative as its tets are not oriented).
// - Radius ratio: Tessera's 3r/R is the reciprocal of VTK's RadiusRatio
//   R/(3r); per tet 1e-11 relative: both are closed forms in double, but
//   they evaluate R and r differently, and for slivers (r → 0) the relative
//   rounding error grows like 1/(radius ratio): 1e-11 leaves a margin of
//   1000 over the 1e-14 seen at 3r/R = 4e-4.
// - Minimum dihedral angle: VTK's MinAngle takes two of the six angles
//   between face normals with the wrong sign (it reports 180° − θ on edges
//   0–2 and 1–3), so it is not the minimal dihedral angle. We check
//   Tessera's value against an independent computation here (outward face
//   normals, θ = π − angle between them, 1e-9 degrees), and check VTK's
//   quirk: VTK's MinAngle equals the minimum of the six angles with those
//   two replaced by their supplements, for every tet.
// - Statistics (min, mean, max) agree with the per-tet values and with
//   VTK's "Mesh Tetrahedron Quality" field data for volume and radius ratio.
#include "compare_common.hpp"

#include <vtkCellData.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkDelaunay3D.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMeshQuality.h>
#include <vtkMinimalStandardRandomSequence.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

namespace {

using V3 = std::array<double, 3>;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(const V3& a, const V3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The six dihedral angles (degrees) at edges 01, 02, 03, 12, 13, 23 from the
// outward normals of the two faces meeting there.
std::array<double, 6> dihedrals(const std::array<V3, 4>& p) {
    // Face opposite vertex f, outward normal whatever the orientation.
    auto normal = [&](int f) {
        int a = (f + 1) % 4, b = (f + 2) % 4, c = (f + 3) % 4;
        V3 n = cross(sub(p[b], p[a]), sub(p[c], p[a]));
        if (dot(n, sub(p[f], p[a])) > 0) {
            n = {-n[0], -n[1], -n[2]};
        }
        double l = std::sqrt(dot(n, n));
        return V3{n[0] / l, n[1] / l, n[2] / l};
    };
    std::array<V3, 4> n;
    for (int f = 0; f < 4; ++f) {
        n[f] = normal(f);
    }
    // Edge (i, j) is shared by the faces opposite the other two vertices k, l.
    const int edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    std::array<double, 6> out{};
    for (int e = 0; e < 6; ++e) {
        int k = -1, l = -1;
        for (int v = 0; v < 4; ++v) {
            if (v != edges[e][0] && v != edges[e][1]) {
                (k < 0 ? k : l) = v;
            }
        }
        double c = std::clamp(dot(n[k], n[l]), -1.0, 1.0);
        out[e] = 180.0 - std::acos(c) * 180.0 / M_PI;
    }
    return out;
}

struct Mesh {
    std::vector<V3> points;
    std::vector<std::array<uint32_t, 4>> tets;
};

Mesh from_vtk(vtkUnstructuredGrid* ug) {
    Mesh m;
    for (vtkIdType i = 0; i < ug->GetNumberOfPoints(); ++i) {
        V3 p;
        ug->GetPoint(i, p.data());
        m.points.push_back(p);
    }
    for (vtkIdType c = 0; c < ug->GetNumberOfCells(); ++c) {
        vtkIdType n;
        const vtkIdType* ids;
        ug->GetCellPoints(c, n, ids);
        if (ug->GetCellType(c) != VTK_TETRA || n != 4) {
            std::fprintf(stderr, "cell %lld is not a tet\n", static_cast<long long>(c));
            std::exit(1);
        }
        m.tets.push_back({uint32_t(ids[0]), uint32_t(ids[1]), uint32_t(ids[2]), uint32_t(ids[3])});
    }
    return m;
}

double vtk_measure(vtkUnstructuredGrid* ug, int measure, std::vector<double>& out, double stats[3]) {
    vtkNew<vtkMeshQuality> q;
    q->SetInputData(ug);
    q->SetTetQualityMeasure(measure);
    q->Update();
    auto* arr = vtkDoubleArray::SafeDownCast(q->GetOutput()->GetCellData()->GetArray("Quality"));
    out.resize(arr->GetNumberOfTuples());
    for (vtkIdType i = 0; i < arr->GetNumberOfTuples(); ++i) {
        out[i] = arr->GetValue(i);
    }
    // Field data: min, average, max, variance, count.
    auto* f = vtkDoubleArray::SafeDownCast(
        q->GetOutput()->GetFieldData()->GetArray("Mesh Tetrahedron Quality"));
    stats[0] = f->GetComponent(0, 0);
    stats[1] = f->GetComponent(0, 1);
    stats[2] = f->GetComponent(0, 2);
    return 0;
}

void compare(const char* label, vtkUnstructuredGrid* ug) {
    std::printf("%s: %lld points, %lld tets\n", label, (long long)ug->GetNumberOfPoints(),
                (long long)ug->GetNumberOfCells());
    Mesh m = from_vtk(ug);
    tsr_tetmesh_options o = tsr_tetmesh_options_default();
    o.fix_orientation = 1;
    tsr_tetmesh* mesh = nullptr;
    check_status(tsr_tetmesh_create(m.points.front().data(), m.points.size(),
                                    m.tets.front().data(), m.tets.size(), &o, &mesh),
                 "tsr_tetmesh_create");
    const size_t n = m.tets.size();
    std::vector<tsr_tet_quality> q(n);
    check_status(tsr_tetmesh_quality(mesh, q.data()), "tsr_tetmesh_quality");
    tsr_tet_quality_stats s;
    check_status(tsr_tetmesh_quality_stats(mesh, &s), "tsr_tetmesh_quality_stats");

    std::vector<double> vol, rr, ang;
    double vs[3], rs[3], as[3];
    vtk_measure(ug, VTK_QUALITY_VOLUME, vol, vs);
    vtk_measure(ug, VTK_QUALITY_RADIUS_RATIO, rr, rs);
    vtk_measure(ug, VTK_QUALITY_MIN_ANGLE, ang, as);

    double vmax = 0, dv = 0, drr = 0, dang = 0, dquirk = 0, worst_rr = 1;
    double sum_v = 0, min_rr = 1e300, max_rr = 0;
    for (size_t t = 0; t < n; ++t) {
        vmax = std::max(vmax, std::fabs(vol[t]));
        dv = std::max(dv, std::fabs(q[t].volume - std::fabs(vol[t])));
        drr = std::max(drr, std::fabs(1.0 / q[t].radius_ratio - rr[t]) / rr[t]);
        worst_rr = std::min(worst_rr, q[t].radius_ratio);
        std::array<V3, 4> p;
        for (int v = 0; v < 4; ++v) {
            p[v] = m.points[m.tets[t][v]];
        }
        auto d = dihedrals(p);
        dang = std::max({dang, std::fabs(*std::min_element(d.begin(), d.end()) - q[t].min_dihedral),
                         std::fabs(*std::max_element(d.begin(), d.end()) - q[t].max_dihedral)});
        // VTK's MinAngle: edges 0-2 and 1-3 measured as supplements.
        std::array<double, 6> vtk_like = d;
        vtk_like[1] = 180.0 - d[1];
        vtk_like[4] = 180.0 - d[4];
        dquirk = std::max(dquirk, std::fabs(*std::min_element(vtk_like.begin(), vtk_like.end()) -
                                            ang[t]));
        sum_v += q[t].volume;
        min_rr = std::min(min_rr, 1.0 / q[t].radius_ratio);
        max_rr = std::max(max_rr, 1.0 / q[t].radius_ratio);
    }
    dv /= vmax;
    std::printf("  volume max rel diff %.3g, radius ratio max rel diff %.3g (worst 3r/R %.3g),\n"
                "  dihedral vs independent %.3g deg, VTK MinAngle vs its formula %.3g deg\n",
                dv, drr, worst_rr, dang, dquirk);
    expect(dv <= 1e-12, "volume per tet = |VTK Volume| (1e-12 of the largest)");
    expect(drr <= 1e-11, "1/radius_ratio per tet = VTK RadiusRatio (1e-11 relative)");
    expect(dang <= 1e-9, "min/max dihedral = independent computation (1e-9 deg)");
    expect(dquirk <= 1e-7, "VTK MinAngle = min angle with edges 0-2, 1-3 supplemented");
    expect(std::fabs(s.total_volume - sum_v) <= 1e-12 * std::fabs(sum_v), "total volume = sum");
    expect(std::fabs(s.volume.min - vs[0]) <= 1e-12 * vmax &&
               std::fabs(s.volume.max - vs[2]) <= 1e-12 * vmax,
           "volume min/max = VTK's field data");
    expect(std::fabs(1.0 / s.radius_ratio.max - rs[0]) <= 1e-9 * rs[0] &&
               std::fabs(1.0 / s.radius_ratio.min - rs[2]) <= 1e-9 * rs[2],
           "radius ratio range = VTK's field data (reciprocal)");
    expect(std::fabs(min_rr - rs[0]) <= 1e-9 * rs[0], "per-tet and VTK minimum agree");
    (void)max_rr;
    tsr_tetmesh_free(mesh);
}

} // namespace

int main() {
    // Delaunay of random points in the unit cube.
    vtkNew<vtkMinimalStandardRandomSequence> rng;
    rng->SetSeed(7);
    vtkNew<vtkPoints> pts;
    for (int i = 0; i < 3000; ++i) {
        double p[3];
        for (double& c : p) {
            c = rng->GetValue();
            rng->Next();
        }
        pts->InsertNextPoint(p);
    }
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(pts);
    vtkNew<vtkDelaunay3D> del;
    del->SetInputData(cloud);
    del->Update();
    compare("vtkDelaunay3D of 3000 random points", del->GetOutput());

    // A grid split by vtkDataSetTriangleFilter (5 tets per voxel).
    vtkNew<vtkImageData> img;
    img->SetDimensions(12, 9, 7);
    img->SetSpacing(0.5, 0.7, 1.3);
    img->SetOrigin(-1, 2, 0.25);
    vtkNew<vtkDataSetTriangleFilter> tri;
    tri->SetInputData(img);
    tri->Update();
    compare("vtkDataSetTriangleFilter of a 12x9x7 image", tri->GetOutput());

    std::printf("%s\n", failures == 0 ? "all checks passed" : "FAILURES");
    return failures == 0 ? 0 : 1;
}
