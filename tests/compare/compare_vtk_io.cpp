// compare_vtk_io: files written by Tessera are read by VTK 9 and files written
// by VTK are read by Tessera, with dims, origin, spacing, scalar type and every
// sample bit-exact (the formats store the samples in the grid's own type, and
// both sides print doubles/floats with enough digits to round-trip).
//
//  * Tessera -> VTK: VTK legacy STRUCTURED_POINTS (binary and ASCII) through
//    vtkStructuredPointsReader; NRRD (raw, gzip and ascii; attached and
//    detached) through vtkNrrdReader, except attached ascii, which VTK 9.1's
//    vtkNrrdReader cannot read (it parses the data from the start of the file,
//    header included). vtkNrrdReader also takes a fastest axis of 9 or fewer
//    samples for vector components, so the grids here have nx >= 10. Two more
//    VTK 9.1 reader limits are skipped (and printed): detached gzip data that is
//    larger than the uncompressed samples (vtkImageReader2 takes the excess
//    for a header and seeks into the gzip stream), and ascii uint8 samples
//    (read with operator>> into unsigned char, i.e. as characters).
//  * VTK -> Tessera: vtkStructuredPointsWriter, binary and ASCII. VTK writes
//    ORIGIN, SPACING and ASCII samples with 6 significant digits, so Tessera's
//    reading of each file is compared with VTK's own reader of the same file.
//
//   compare_vtk_io <scratch directory>
#include <tessera.hpp>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkStructuredPoints.h>
#include <vtkStructuredPointsReader.h>
#include <vtkStructuredPointsWriter.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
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

int vtk_type_of(tsr_scalar_type t) {
    switch (t) {
    case TSR_SCALAR_U8: return VTK_UNSIGNED_CHAR;
    case TSR_SCALAR_U16: return VTK_UNSIGNED_SHORT;
    case TSR_SCALAR_I16: return VTK_SHORT;
    default: return VTK_FLOAT;
    }
}

long long file_size(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    return in ? static_cast<long long>(in.tellg()) : -1;
}

long long raw_bytes(const tessera::Grid& g) {
    const long long n = static_cast<long long>(g.values().size);
    switch (g.scalar_type()) {
    case TSR_SCALAR_U8: return n;
    case TSR_SCALAR_U16:
    case TSR_SCALAR_I16: return 2 * n;
    default: return 4 * n;
    }
}

// Compares a Tessera grid with a VTK image: geometry, type and samples (as float, bitwise).
std::string differences(const tessera::Grid& g, vtkImageData* image) {
    if (image == nullptr) return "no image";
    int d[3];
    double o[3], s[3];
    image->GetDimensions(d);
    image->GetOrigin(o);
    image->GetSpacing(s);
    const auto dims = g.dims();
    const auto origin = g.origin();
    const auto spacing = g.spacing();
    for (size_t a = 0; a < 3; ++a) {
        if (static_cast<size_t>(d[a]) != dims[a]) return "dims differ on axis " + std::to_string(a);
        if (o[a] != origin[a]) return "origin differs on axis " + std::to_string(a);
        if (s[a] != spacing[a]) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "spacing differs on axis %zu: %.17g vs %.17g", a, s[a], spacing[a]);
            return buf;
        }
    }
    vtkDataArray* arr = image->GetPointData()->GetScalars();
    if (arr == nullptr) return "no scalars";
    if (arr->GetDataType() != vtk_type_of(g.scalar_type())) {
        return std::string("scalar type differs: VTK ") + arr->GetDataTypeAsString();
    }
    const tessera::Values v = g.values();
    if (static_cast<size_t>(arr->GetNumberOfTuples()) != v.size || arr->GetNumberOfComponents() != 1) {
        return "sample count differs";
    }
    for (size_t i = 0; i < v.size; ++i) {
        const float f = static_cast<float>(arr->GetComponent(static_cast<vtkIdType>(i), 0));
        if (std::memcmp(&f, &v.data[i], sizeof f) != 0) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "sample %zu differs: VTK %.9g vs Tessera %.9g", i, static_cast<double>(f),
                          static_cast<double>(v.data[i]));
            return buf;
        }
    }
    return std::string();
}

void tessera_to_vtk(const tessera::Grid& g, const std::string& dir, const std::string& tag) {
    for (bool binary : {true, false}) {
        const std::string path = dir + "/" + tag + (binary ? "_binary.vtk" : "_ascii.vtk");
        g.save_vtk(path, binary);
        vtkNew<vtkStructuredPointsReader> reader;
        reader->SetFileName(path.c_str());
        reader->Update();
        const std::string diff = differences(g, reader->GetOutput());
        report(diff.empty(), "Tessera -> vtkStructuredPointsReader: " + path, diff);
    }
    struct Nrrd {
        const char* suffix;
        tsr_nrrd_encoding encoding;
        bool detached;
    };
    for (const Nrrd& c : {Nrrd{"_raw.nrrd", TSR_NRRD_RAW, false}, Nrrd{"_raw.nhdr", TSR_NRRD_RAW, true},
                          Nrrd{"_gzip.nrrd", TSR_NRRD_GZIP, false}, Nrrd{"_gzip.nhdr", TSR_NRRD_GZIP, true},
                          Nrrd{"_ascii.nhdr", TSR_NRRD_ASCII, true}}) {
        const std::string path = dir + "/" + tag + c.suffix;
        g.save_nrrd(path, tessera::NrrdWriteOptions(c.encoding, c.detached));
        if (c.encoding == TSR_NRRD_GZIP && c.detached &&
            file_size(dir + "/" + tag + "_gzip.raw.gz") > raw_bytes(g)) {
            std::printf("[skip] %s: vtkNrrdReader misreads detached gzip data larger than the raw samples\n",
                        path.c_str());
            continue;
        }
        if (c.encoding == TSR_NRRD_ASCII && g.scalar_type() == TSR_SCALAR_U8) {
            std::printf("[skip] %s: vtkNrrdReader reads ascii uint8 samples as characters\n", path.c_str());
            continue;
        }
        vtkNew<vtkNrrdReader> reader;
        reader->SetFileName(path.c_str());
        reader->Update();
        const std::string diff = differences(g, reader->GetOutput());
        report(diff.empty(), "Tessera -> vtkNrrdReader: " + path, diff);
    }
}

void vtk_to_tessera(const std::string& dir) {
    // A float image with a non-trivial geometry and values that need all 9 digits.
    vtkNew<vtkImageData> image;
    image->SetDimensions(6, 4, 3);
    image->SetOrigin(-0.3, 1.0 / 7.0, 2.5e-4);
    image->SetSpacing(0.1, 2.0 / 3.0, 1.25);
    image->AllocateScalars(VTK_FLOAT, 1);
    float* p = static_cast<float*>(image->GetScalarPointer());
    for (int i = 0; i < 6 * 4 * 3; ++i) {
        p[i] = 1.0f / static_cast<float>(i + 3) - 0.1f * static_cast<float>(i % 5);
    }
    for (bool binary : {true, false}) {
        const std::string path = dir + (binary ? "/vtk_written_binary.vtk" : "/vtk_written_ascii.vtk");
        vtkNew<vtkStructuredPointsWriter> writer;
        writer->SetInputData(image);
        writer->SetFileName(path.c_str());
        if (binary) {
            writer->SetFileTypeToBinary();
        } else {
            writer->SetFileTypeToASCII();
        }
        writer->Write();
        vtkNew<vtkStructuredPointsReader> reader;
        reader->SetFileName(path.c_str());
        reader->Update();
        try {
            const tessera::Grid g = tessera::Grid::load(path);
            const std::string diff = differences(g, reader->GetOutput());
            report(diff.empty(), "vtkStructuredPointsWriter -> Tessera: " + path, diff);
        } catch (const tessera::Error& e) {
            report(false, "vtkStructuredPointsWriter -> Tessera: " + path, std::string(e.status_name()) + ": " + e.what());
        }
    }
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: compare_vtk_io <scratch directory>\n");
        return 2;
    }
    const std::string dir = argv[1];
    try {
        const tessera::Grid ml = tessera::Grid::marschner_lobb(17);
        std::vector<int16_t> i16(11 * 5 * 3);
        std::vector<uint8_t> u8(11 * 5 * 3);
        std::vector<uint16_t> u16(11 * 5 * 3);
        for (size_t i = 0; i < i16.size(); ++i) {
            i16[i] = static_cast<int16_t>(static_cast<int>(i * 977 % 65536) - 32768);
            u8[i] = static_cast<uint8_t>(i * 7 % 256);
            u16[i] = static_cast<uint16_t>(i * 631 % 65536);
        }
        const std::array<size_t, 3> dims{11, 5, 3};
        const std::array<double, 3> origin{0.1, -2.7, 1e-3}, spacing{0.3, 1.0 / 3.0, 7.25};
        tessera_to_vtk(ml, dir, "f32");
        tessera_to_vtk(tessera::Grid::create(dims, origin, spacing, i16), dir, "i16");
        tessera_to_vtk(tessera::Grid::create(dims, origin, spacing, u8), dir, "u8");
        tessera_to_vtk(tessera::Grid::create(dims, origin, spacing, u16), dir, "u16");
        vtk_to_tessera(dir);
    } catch (const tessera::Error& e) {
        report(false, "unexpected tessera::Error", std::string(e.status_name()) + ": " + e.what());
    }
    std::printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
