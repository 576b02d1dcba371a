// compare_vtk_surface_io: surface files written by Tessera are read by VTK 9's
// readers, and files written by VTK's writers are read by Tessera, with
// identical connectivity and point coordinates: bit-exact where both sides
// carry doubles, equal after rounding to float where the format (or VTK's
// reader) holds floats.
//
// The mesh is a closed pentagonal prism (two pentagons, five quads) whose
// coordinates are not floats (thirds, cosines), with per-vertex normals and a
// double attribute.
//
//  * Tessera -> VTK: binary little-endian PLY of doubles (vtkPLYReader reads
//    x y z into float points), OBJ (vtkOBJReader: float points), binary STL
//    of floats (vtkSTLReader merges equal corners in order of first
//    appearance, as Tessera does), VTK legacy 4.2 ASCII with round-trip
//    doubles (vtkPolyDataReader: double points, scalars and normals, bit-exact).
//  * VTK -> Tessera: vtkPLYWriter binary (big endian, its default), binary
//    little endian and ASCII (float points); vtkPolyDataWriter ASCII and
//    binary (version 5.1, OFFSETS/CONNECTIVITY; double points, SCALARS and
//    NORMALS), polygons and, in a second mesh, triangle strips (compared with
//    vtkTriangleFilter's decomposition). VTK 9.1 writes ASCII doubles with 11
//    significant digits (0.7999999999999999 becomes "0.8"), so ASCII files
//    are compared with vtkPolyDataReader's reading of them, binary ones with
//    the original doubles; vtkSTLWriter binary and ASCII (of
//    the triangulated mesh; VTK reads ASCII STL into floats, Tessera into
//    doubles, so those are compared after rounding to float).
//
//   compare_vtk_surface_io <scratch directory>
#include <tessera.hpp>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkPolyDataWriter.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace {

int checks = 0;
int failures = 0;

void report(bool ok, const std::string& what, const std::string& detail = std::string()) {
    ++checks;
    if (!ok) {
        ++failures;
    }
    std::printf("[%s] %s%s%s\n", ok ? "ok" : "FAIL", what.c_str(), detail.empty() ? "" : " -- ", detail.c_str());
}

using Points = std::vector<std::array<double, 3>>;
using Faces = std::vector<std::vector<uint32_t>>;

struct Mesh {
    Points points;
    Faces faces;
    Points normals;            // empty when none
    std::vector<double> scalars; // empty when none
};

// The closed pentagonal prism: bottom ring 0..4 at z = -0.3, top ring 5..9 at
// z = 1/3, radius 0.7 around (0.1, 0.2); faces counter-clockwise from outside.
Mesh prism() {
    Mesh m;
    const double pi = std::acos(-1.0);
    for (int ring = 0; ring < 2; ++ring) {
        for (int k = 0; k < 5; ++k) {
            const double a = 2.0 * pi * k / 5.0;
            m.points.push_back({0.1 + 0.7 * std::cos(a), 0.2 + 0.7 * std::sin(a), ring ? 1.0 / 3.0 : -0.3});
        }
    }
    m.faces.push_back({0, 4, 3, 2, 1});
    m.faces.push_back({5, 6, 7, 8, 9});
    for (uint32_t k = 0; k < 5; ++k) {
        const uint32_t n = (k + 1) % 5;
        m.faces.push_back({k, n, n + 5, k + 5});
    }
    for (const auto& p : m.points) {
        m.normals.push_back({p[0] - 0.1, p[1] - 0.2, p[2] - 0.0166});
        m.scalars.push_back(p[0] * p[1] / 7.0);
    }
    return m;
}

tessera::Surface to_tessera(const Mesh& m) {
    tessera::Surface s = tessera::Surface::create(m.points, m.faces);
    if (!m.normals.empty()) {
        s.set_normals(m.normals);
    }
    if (!m.scalars.empty()) {
        s.add_attribute("height", m.scalars);
    }
    return s;
}

Mesh from_tessera(const tessera::Surface& s) {
    Mesh m;
    m.points.assign(s.positions(), s.positions() + s.num_vertices());
    m.faces = s.faces();
    if (s.normals() != nullptr) {
        m.normals.assign(s.normals(), s.normals() + s.num_vertices());
    }
    if (s.num_attributes() > 0) {
        m.scalars.assign(s.attribute(0), s.attribute(0) + s.num_vertices());
    }
    return m;
}

// Points and polygons of a vtkPolyData (polys, then strips decomposed).
Mesh from_vtk(vtkPolyData* pd) {
    Mesh m;
    for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
        double p[3];
        pd->GetPoint(i, p);
        m.points.push_back({p[0], p[1], p[2]});
    }
    vtkCellArray* polys = pd->GetPolys();
    vtkNew<vtkIdList> ids;
    polys->InitTraversal();
    while (polys->GetNextCell(ids)) {
        std::vector<uint32_t> f;
        for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
            f.push_back(static_cast<uint32_t>(ids->GetId(k)));
        }
        m.faces.push_back(f);
    }
    if (vtkDataArray* n = pd->GetPointData()->GetNormals()) {
        for (vtkIdType i = 0; i < n->GetNumberOfTuples(); ++i) {
            double v[3];
            n->GetTuple(i, v);
            m.normals.push_back({v[0], v[1], v[2]});
        }
    }
    if (vtkDataArray* s = pd->GetPointData()->GetScalars()) {
        for (vtkIdType i = 0; i < s->GetNumberOfTuples(); ++i) {
            m.scalars.push_back(s->GetTuple1(i));
        }
    }
    return m;
}

// A vtkPolyData of the mesh: double or float points, polygons, and the
// normals and scalars (double) as the active point data.
vtkSmartPointer<vtkPolyData> to_vtk(const Mesh& m, bool float_points) {
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> pts;
    pts->SetDataType(float_points ? VTK_FLOAT : VTK_DOUBLE);
    for (const auto& p : m.points) {
        pts->InsertNextPoint(p.data());
    }
    pd->SetPoints(pts);
    vtkNew<vtkCellArray> polys;
    for (const auto& f : m.faces) {
        std::vector<vtkIdType> ids(f.begin(), f.end());
        polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
    pd->SetPolys(polys);
    if (!m.normals.empty()) {
        vtkNew<vtkDoubleArray> n;
        n->SetName("Normals");
        n->SetNumberOfComponents(3);
        for (const auto& v : m.normals) {
            n->InsertNextTuple(v.data());
        }
        pd->GetPointData()->SetNormals(n);
    }
    if (!m.scalars.empty()) {
        vtkNew<vtkDoubleArray> s;
        s->SetName("height");
        for (double v : m.scalars) {
            s->InsertNextValue(v);
        }
        pd->GetPointData()->SetScalars(s);
    }
    return pd;
}

// x rounded to float. Through a volatile: GCC 12.2 at -O3 vectorises loops of
// static_cast<double>(static_cast<float>(x)) into plain copies (the round
// trip is dropped for some or all elements), which -O2 does not.
double to_float(double x) {
    volatile float f = static_cast<float>(x);
    return static_cast<double>(f);
}

Points rounded(const Points& p) {
    Points r;
    r.reserve(p.size());
    for (const auto& q : p) {
        r.push_back({to_float(q[0]), to_float(q[1]), to_float(q[2])});
    }
    return r;
}

// Fan triangles of the faces (v0, vk, vk+1), as Tessera triangulates.
Faces fan(const Faces& faces) {
    Faces t;
    for (const auto& f : faces) {
        for (size_t k = 1; k + 1 < f.size(); ++k) {
            t.push_back({f[0], f[k], f[k + 1]});
        }
    }
    return t;
}

// The corners of every face, face after face (compares meshes whose
// vertices were renumbered, as STL readers do).
Points corners(const Points& points, const Faces& faces) {
    Points c;
    for (const auto& f : faces) {
        for (uint32_t v : f) {
            c.push_back(points[v]);
        }
    }
    return c;
}

std::string first_difference(const Points& a, const Points& b) {
    if (a.size() != b.size()) {
        return std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " points";
    }
    for (size_t i = 0; i < a.size(); ++i) {
        for (size_t k = 0; k < 3; ++k) {
            if (a[i][k] != b[i][k]) {
                char buf[160];
                std::snprintf(buf, sizeof buf, "point %zu component %zu: %.17g vs %.17g", i, k, a[i][k], b[i][k]);
                return buf;
            }
        }
    }
    return "";
}

void same_points(const std::string& what, const Points& got, const Points& want) {
    const std::string d = first_difference(got, want);
    report(d.empty(), what, d);
}

void same_faces(const std::string& what, const Faces& got, const Faces& want) {
    std::string d;
    if (got.size() != want.size()) {
        d = std::to_string(got.size()) + " vs " + std::to_string(want.size()) + " faces";
    } else {
        for (size_t i = 0; i < got.size() && d.empty(); ++i) {
            if (got[i] != want[i]) {
                d = "face " + std::to_string(i) + " differs";
            }
        }
    }
    report(d.empty(), what, d);
}

template <class Reader> vtkSmartPointer<vtkPolyData> read_vtk(const std::string& path) {
    vtkNew<Reader> r;
    r->SetFileName(path.c_str());
    r->Update();
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->DeepCopy(r->GetOutput());
    return pd;
}

void tessera_to_vtk(const std::string& dir) {
    std::printf("\n-- Tessera writes, VTK reads\n");
    const Mesh m = prism();
    const tessera::Surface s = to_tessera(m);

    s.save(dir + "/t.ply");
    {
        auto pd = read_vtk<vtkPLYReader>(dir + "/t.ply");
        const Mesh v = from_vtk(pd);
        report(pd->GetPoints()->GetDataType() == VTK_FLOAT, "PLY: vtkPLYReader holds float points");
        same_points("PLY: vtkPLYReader's points are Tessera's doubles rounded to float", v.points, rounded(m.points));
        same_faces("PLY: vtkPLYReader's polygons", v.faces, m.faces);
        same_points("PLY: vtkPLYReader's normals (float)", v.normals, rounded(m.normals));
    }

    // OBJ without normals: vtkOBJReader keeps the vertex order only when no
    // normal or texture indices are involved.
    tessera::Surface plain = tessera::Surface::create(m.points, m.faces);
    plain.save(dir + "/t.obj");
    {
        auto pd = read_vtk<vtkOBJReader>(dir + "/t.obj");
        const Mesh v = from_vtk(pd);
        same_points("OBJ: vtkOBJReader's points are Tessera's doubles rounded to float", v.points, rounded(m.points));
        same_faces("OBJ: vtkOBJReader's polygons", v.faces, m.faces);
    }
    // OBJ with normals (f a//a): VTK's reading of the same file.
    s.save(dir + "/tn.obj");
    {
        auto pd = read_vtk<vtkOBJReader>(dir + "/tn.obj");
        const Mesh v = from_vtk(pd);
        same_points("OBJ with normals: vtkOBJReader's points", v.points, rounded(m.points));
        same_faces("OBJ with normals: vtkOBJReader's polygons", v.faces, m.faces);
        same_points("OBJ with normals: vtkOBJReader's normals (float)", v.normals, rounded(m.normals));
    }

    s.save(dir + "/t.stl");
    {
        auto pd = read_vtk<vtkSTLReader>(dir + "/t.stl");
        const Mesh v = from_vtk(pd);
        const Mesh t = from_tessera(tessera::Surface::load(dir + "/t.stl"));
        report(v.points.size() == m.points.size(), "STL: vtkSTLReader merges the corners into the 10 vertices");
        same_points("STL: vtkSTLReader's triangle corners are Tessera's fan triangles' in float",
                    corners(v.points, v.faces), corners(rounded(m.points), fan(m.faces)));
        same_points("STL: Tessera reads its STL as VTK does", t.points, v.points);
        same_faces("STL: Tessera's triangles of its STL", t.faces, v.faces);
    }

    s.save(dir + "/t.vtk");
    {
        auto pd = read_vtk<vtkPolyDataReader>(dir + "/t.vtk");
        const Mesh v = from_vtk(pd);
        report(pd->GetPoints()->GetDataType() == VTK_DOUBLE, "VTK: vtkPolyDataReader holds double points");
        same_points("VTK: vtkPolyDataReader's points, bit-exact", v.points, m.points);
        same_faces("VTK: vtkPolyDataReader's polygons", v.faces, m.faces);
        same_points("VTK: vtkPolyDataReader's normals, bit-exact", v.normals, m.normals);
        report(v.scalars == m.scalars, "VTK: vtkPolyDataReader's scalars, bit-exact");
    }
}

template <class Writer> void write_vtk(Writer* w, vtkPolyData* pd, const std::string& path) {
    w->SetInputData(pd);
    w->SetFileName(path.c_str());
    w->Write();
}

void vtk_to_tessera(const std::string& dir) {
    std::printf("\n-- VTK writes, Tessera reads\n");
    const Mesh m = prism();

    // PLY: vtkPLYWriter writes float x y z.
    {
        auto pd = to_vtk(Mesh{m.points, m.faces, {}, {}}, true);
        const Points want = rounded(m.points);
        struct Variant {
            const char* name;
            int type;  // VTK_BINARY or VTK_ASCII
            int order; // VTK_BIG_ENDIAN or VTK_LITTLE_ENDIAN
        };
        for (const Variant& var : {Variant{"binary big endian (default)", VTK_BINARY, -1},
                                   Variant{"binary little endian", VTK_BINARY, VTK_LITTLE_ENDIAN},
                                   Variant{"ASCII", VTK_ASCII, -1}}) {
            vtkNew<vtkPLYWriter> w;
            w->SetFileType(var.type);
            if (var.order >= 0) {
                w->SetDataByteOrder(var.order);
            }
            const std::string path = dir + "/v_" + std::to_string(var.type) + "_" + std::to_string(var.order) + ".ply";
            write_vtk(w.Get(), pd, path);
            const Mesh t = from_tessera(tessera::Surface::load(path));
            const std::string what = std::string("vtkPLYWriter ") + var.name + ": Tessera's ";
            same_points(what + "points are the float points", t.points, want);
            same_faces(what + "polygons", t.faces, m.faces);
        }
    }

    // VTK legacy polydata, ASCII and binary: polygons with double points,
    // scalars and normals.
    {
        auto pd = to_vtk(m, false);
        for (int type : {VTK_ASCII, VTK_BINARY}) {
            vtkNew<vtkPolyDataWriter> w;
            w->SetFileType(type);
            const std::string path = dir + (type == VTK_ASCII ? "/v_ascii.vtk" : "/v_binary.vtk");
            write_vtk(w.Get(), pd, path);
            const Mesh t = from_tessera(tessera::Surface::load(path));
            const Mesh v = from_vtk(read_vtk<vtkPolyDataReader>(path));
            const std::string what = std::string("vtkPolyDataWriter ") + (type == VTK_ASCII ? "ASCII" : "binary");
            same_points(what + ": Tessera's points are vtkPolyDataReader's", t.points, v.points);
            same_faces(what + ": Tessera's polygons", t.faces, m.faces);
            same_points(what + ": Tessera's normals are vtkPolyDataReader's", t.normals, v.normals);
            report(t.scalars == v.scalars, what + ": Tessera's scalars are vtkPolyDataReader's");
            if (type == VTK_BINARY) {
                same_points(what + ": points bit-exact", t.points, m.points);
                same_points(what + ": normals bit-exact", t.normals, m.normals);
                report(t.scalars == m.scalars, what + ": scalars bit-exact");
            }
        }
    }

    // Triangle strips around the prism's side (one strip 0 5 1 6 … 0 5, closed
    // ring) and the two pentagons as strips too.
    {
        auto pd = vtkSmartPointer<vtkPolyData>::New();
        vtkNew<vtkPoints> pts;
        pts->SetDataType(VTK_DOUBLE);
        for (const auto& p : m.points) {
            pts->InsertNextPoint(p.data());
        }
        pd->SetPoints(pts);
        vtkNew<vtkCellArray> strips;
        const vtkIdType side[12] = {5, 0, 6, 1, 7, 2, 8, 3, 9, 4, 5, 0};
        const vtkIdType top[5] = {5, 6, 9, 7, 8};
        const vtkIdType bottom[5] = {0, 4, 1, 3, 2};
        strips->InsertNextCell(12, side);
        strips->InsertNextCell(5, top);
        strips->InsertNextCell(5, bottom);
        pd->SetStrips(strips);
        vtkNew<vtkTriangleFilter> tri;
        tri->SetInputData(pd);
        tri->Update();
        const Mesh want = from_vtk(tri->GetOutput());
        for (int type : {VTK_ASCII, VTK_BINARY}) {
            vtkNew<vtkPolyDataWriter> w;
            w->SetFileType(type);
            const std::string path = dir + (type == VTK_ASCII ? "/strips_ascii.vtk" : "/strips_binary.vtk");
            write_vtk(w.Get(), pd, path);
            tessera::Surface s = tessera::Surface::load(path);
            const Mesh t = from_tessera(s);
            const std::string what = std::string("strips, ") + (type == VTK_ASCII ? "ASCII" : "binary");
            if (type == VTK_BINARY) {
                same_points(what + ": points bit-exact", t.points, m.points);
            } else {
                same_points(what + ": Tessera's points are vtkPolyDataReader's", t.points,
                            from_vtk(read_vtk<vtkPolyDataReader>(path)).points);
            }
            same_faces(what + ": Tessera's triangles are vtkTriangleFilter's", t.faces, want.faces);
            const tessera::SurfaceTopology top_ = s.topology();
            report(top_.closed && top_.oriented && top_.euler_characteristic == 2,
                   what + ": the strips close the prism, consistently oriented");
        }
    }

    // STL of the triangulated mesh, binary and ASCII.
    {
        auto pd = to_vtk(Mesh{m.points, fan(m.faces), {}, {}}, false);
        for (int type : {VTK_BINARY, VTK_ASCII}) {
            vtkNew<vtkSTLWriter> w;
            w->SetFileType(type);
            const std::string path = dir + (type == VTK_ASCII ? "/v_ascii.stl" : "/v_binary.stl");
            write_vtk(w.Get(), pd, path);
            const Mesh t = from_tessera(tessera::Surface::load(path));
            const Mesh v = from_vtk(read_vtk<vtkSTLReader>(path));
            const std::string what = std::string("vtkSTLWriter ") + (type == VTK_ASCII ? "ASCII" : "binary");
            if (type == VTK_BINARY) {
                same_points(what + ": Tessera's points are vtkSTLReader's", t.points, v.points);
            } else {
                same_points(what + ": Tessera's points rounded to float are vtkSTLReader's", rounded(t.points),
                            v.points);
            }
            same_faces(what + ": Tessera's triangles are vtkSTLReader's", t.faces, v.faces);
            const Points want = corners(rounded(m.points), fan(m.faces));
            if (type == VTK_BINARY) {
                same_points(what + ": Tessera's triangle corners are the float corners", corners(t.points, t.faces),
                            want);
            } else {
                same_points(what + ": Tessera's triangle corners rounded to float are the float corners",
                            corners(rounded(t.points), t.faces), want);
            }
        }
    }
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: compare_vtk_surface_io <scratch directory>\n");
        return 2;
    }
    const std::string dir = argv[1];
    std::printf("compare_vtk_surface_io: Tessera %s\n", tessera::version().c_str());
    try {
        tessera_to_vtk(dir);
        vtk_to_tessera(dir);
    } catch (const tessera::Error& e) {
        std::printf("[FAIL] tessera::Error %s: %s\n", e.status_name(), e.what());
        return 1;
    }
    std::printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
