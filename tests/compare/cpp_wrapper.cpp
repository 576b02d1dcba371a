// cpp_wrapper: exercises bindings/cpp/tessera.hpp: RAII and moves, exceptions
// carrying the C status and message, the four scalar types, getters, file
// round trips through the wrapper (NRRD raw/gzip/ascii, attached and detached;
// VTK binary and ASCII; raw in both byte orders) that must be bit-exact, and
// sample_batch equal to sample bit for bit in every mode and thread count.
//
//   cpp_wrapper <scratch directory>
#include <tessera.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

int checks = 0;
int failures = 0;

void report(bool ok, int line, const char* what, const std::string& detail = std::string()) {
    ++checks;
    if (!ok) {
        ++failures;
    }
    std::printf("[%s] line %d: %s%s%s\n", ok ? "ok" : "FAIL", line, what, detail.empty() ? "" : " -- ",
                detail.c_str());
}

#define CHECK(cond) report((cond), __LINE__, #cond)

// Runs `body`, which must throw tessera::Error with status `want` and a
// message containing `needle` that equals tsr_last_error_message().
template <class F>
void expect_throw(F body, tsr_status want, const char* needle, const char* what, int line) {
    try {
        body();
        report(false, line, what, "did not throw");
    } catch (const tessera::Error& e) {
        const std::string msg = e.what();
        const bool ok = e.status() == want && !msg.empty() && msg.find(needle) != std::string::npos &&
                        msg == tsr_last_error_message() &&
                        std::string(e.status_name()) == tsr_status_string(static_cast<uint32_t>(want));
        report(ok, line, what, std::string(e.status_name()) + ": " + msg + " (must mention \"" + needle + "\")");
    } catch (const std::exception& e) {
        report(false, line, what, std::string("wrong exception type: ") + e.what());
    }
}

#define EXPECT_THROW(stmt, want, needle) \
    expect_throw([&]() { stmt; }, (want), (needle), #stmt, __LINE__)

bool same_bits(const tessera::Grid& a, const tessera::Grid& b) {
    const tessera::Values va = a.values();
    const tessera::Values vb = b.values();
    return a.dims() == b.dims() && a.origin() == b.origin() && a.spacing() == b.spacing() &&
           a.scalar_type() == b.scalar_type() && va.size == vb.size &&
           std::memcmp(va.data, vb.data, va.size * sizeof(float)) == 0;
}

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

bool same_sample(const tessera::Sample& s, float value, const std::array<float, 3>& g, uint8_t inside) {
    return std::memcmp(&s.value, &value, sizeof value) == 0 &&
           std::memcmp(s.gradient.data(), g.data(), sizeof(float) * 3) == 0 && s.inside == (inside != 0);
}

void raii_and_moves() {
    std::printf("\n-- RAII, moves, release\n");
    tessera::Grid a = tessera::Grid::marschner_lobb(9);
    tsr_grid* raw = a.handle();
    CHECK(raw != nullptr && static_cast<bool>(a));
    tessera::Grid b = std::move(a);
    CHECK(a.handle() == nullptr && !a && b.handle() == raw);
    tessera::Grid c;
    CHECK(!c);
    c = std::move(b);
    CHECK(!b && c.handle() == raw);
    c = tessera::Grid::marschner_lobb(5); // frees the 9^3 grid
    CHECK(c && c.handle() != nullptr && c.dims() == (std::array<size_t, 3>{5, 5, 5}));
    tsr_grid* released = c.release();
    CHECK(!c && released != nullptr);
    tessera::Grid adopted(released);
    CHECK(adopted.dims()[0] == 5);
    // Methods on an empty grid throw instead of crashing.
    EXPECT_THROW(c.dims(), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_THROW(c.sample({0.0, 0.0, 0.0}), TSR_ERROR_NULL_ARGUMENT, "grid");
}

void exceptions() {
    std::printf("\n-- exceptions carry status and message\n");
    EXPECT_THROW(tessera::Grid::marschner_lobb(1), TSR_ERROR_INVALID_ARGUMENT, "got 1");
    EXPECT_THROW(tessera::Grid::load("/nonexistent-dir/volume.nrrd"), TSR_ERROR_IO, "volume.nrrd");
    const std::vector<float> data(23, 1.0f);
    EXPECT_THROW(tessera::Grid::create({4, 3, 2}, {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, data),
                 TSR_ERROR_INVALID_ARGUMENT, "got 23");
    EXPECT_THROW(tessera::Grid::create({4, 3, 2}, {0.0, 0.0, 0.0}, {1.0, -1.0, 1.0}, data.data(), size_t{24}),
                 TSR_ERROR_INVALID_ARGUMENT, "spacing");
    const tessera::Grid g = tessera::Grid::marschner_lobb(9);
    EXPECT_THROW(g.sample({0.0, std::nan(""), 0.0}), TSR_ERROR_INVALID_ARGUMENT, "finite");
    tessera::SampleOptions bad;
    bad.reconstruction = 42;
    EXPECT_THROW(g.sample({0.0, 0.0, 0.0}, bad), TSR_ERROR_INVALID_ARGUMENT, "reconstruction");
    EXPECT_THROW(tessera::set_num_threads(5000), TSR_ERROR_INVALID_ARGUMENT, "5000");
    tessera::NrrdWriteOptions nbad;
    nbad.encoding = 77;
    EXPECT_THROW(g.save_nrrd("unused.nrrd", nbad), TSR_ERROR_INVALID_ARGUMENT, "encoding");
    // tessera::Error is a std::runtime_error.
    bool caught = false;
    try {
        tessera::check(tsr_grid_create_marschner_lobb(0, nullptr));
    } catch (const std::runtime_error& e) {
        caught = std::string(e.what()).find("out") != std::string::npos;
    }
    CHECK(caught);
    tessera::check(TSR_OK); // does not throw
}

void scalar_types_and_getters() {
    std::printf("\n-- scalar types, getters, locate\n");
    const std::array<size_t, 3> dims{4, 3, 2};
    const std::array<double, 3> origin{-1.5, 0.25, 3.0};
    const std::array<double, 3> spacing{0.5, 0.125, 2.0};
    std::vector<uint8_t> u8(24);
    std::vector<uint16_t> u16(24);
    std::vector<int16_t> i16(24);
    std::vector<float> f32(24);
    for (size_t i = 0; i < 24; ++i) {
        u8[i] = static_cast<uint8_t>(10 * i);
        u16[i] = static_cast<uint16_t>(2000 * i);
        i16[i] = static_cast<int16_t>(-1000 + 90 * static_cast<int>(i));
        f32[i] = 0.1f * static_cast<float>(i);
    }
    const tessera::Grid g8 = tessera::Grid::create(dims, origin, spacing, u8);
    const tessera::Grid g16 = tessera::Grid::create(dims, origin, spacing, u16.data(), u16.size());
    const tessera::Grid gi16 = tessera::Grid::create(dims, origin, spacing, i16);
    const tessera::Grid gf = tessera::Grid::create(dims, origin, spacing, f32);
    CHECK(g8.scalar_type() == TSR_SCALAR_U8 && g16.scalar_type() == TSR_SCALAR_U16 &&
          gi16.scalar_type() == TSR_SCALAR_I16 && gf.scalar_type() == TSR_SCALAR_F32);
    CHECK(g8.values()[23] == 230.0f && g16.values()[23] == 46000.0f && gi16.values()[0] == -1000.0f &&
          gf.values()[5] == 0.1f * 5.0f);
    CHECK(gf.dims() == dims && gf.origin() == origin && gf.spacing() == spacing);
    size_t n = 0;
    for (float v : gf.values()) {
        n += std::isfinite(v) ? 1u : 0u;
    }
    CHECK(n == 24 && gf.values().size == 24);

    const tessera::Location in = gf.locate({-0.6, 0.3, 4.0});
    CHECK(in.inside && in.cell == (std::array<size_t, 3>{1, 0, 0}) && std::fabs(in.alpha[0] - 0.8) < 1e-12 &&
          std::fabs(in.alpha[1] - 0.4) < 1e-12 && std::fabs(in.alpha[2] - 0.5) < 1e-12);
    CHECK(!gf.locate({10.0, 0.3, 4.0}).inside);

    const tessera::Grid ml = tessera::Grid::marschner_lobb(9);
    CHECK(ml.origin() == (std::array<double, 3>{-1.0, -1.0, -1.0}) && ml.spacing()[0] == 0.25);
    const tessera::AnalyticSample e = tessera::marschner_lobb_eval({0.0, 0.0, 0.0});
    const tessera::Sample s = ml.sample({0.0, 0.0, 0.0}, tessera::SampleOptions::nearest());
    // (0,0,0) is a grid vertex: the nearest sample is the signal there, in float.
    CHECK(s.value == static_cast<float>(e.value) && s.inside && s.gradient == (std::array<float, 3>{0, 0, 0}));
    CHECK(tessera::abi_version() == TSR_ABI_VERSION && tessera::abi_compatible() && !tessera::version().empty());
}

void round_trips(const std::string& dir) {
    std::printf("\n-- save/load round trips (bit-exact)\n");
    const tessera::Grid ml = tessera::Grid::marschner_lobb(17);
    std::vector<int16_t> i16(7 * 5 * 3);
    for (size_t i = 0; i < i16.size(); ++i) {
        i16[i] = static_cast<int16_t>(static_cast<int>(i * 977 % 65536) - 32768);
    }
    const tessera::Grid gi = tessera::Grid::create({7, 5, 3}, {0.1, -2.7, 1e-3}, {0.3, 1.0 / 3.0, 7.25}, i16);

    struct Case {
        const char* name;
        tsr_nrrd_encoding encoding;
        bool detached;
        const char* data_file; // expected beside a detached header
    };
    const Case cases[] = {
        {"raw_attached.nrrd", TSR_NRRD_RAW, false, nullptr},
        {"gzip_attached.nrrd", TSR_NRRD_GZIP, false, nullptr},
        {"gzip_detached.nhdr", TSR_NRRD_GZIP, true, "gzip_detached.raw.gz"},
        {"raw_detached.nhdr", TSR_NRRD_RAW, true, "raw_detached.raw"},
        {"ascii_attached.nrrd", TSR_NRRD_ASCII, false, nullptr},
    };
    for (const tessera::Grid* g : {&ml, &gi}) {
        const std::string tag = g == &ml ? "f32_" : "i16_";
        for (const Case& c : cases) {
            const std::string path = dir + "/" + tag + c.name;
            g->save_nrrd(path, tessera::NrrdWriteOptions(c.encoding, c.detached));
            const tessera::Grid back = tessera::Grid::load(path);
            report(same_bits(*g, back), __LINE__, ("NRRD round trip " + tag + c.name).c_str());
            if (c.data_file != nullptr) {
                report(file_exists(dir + "/" + tag + c.data_file), __LINE__,
                       ("detached data file " + tag + c.data_file + " exists").c_str());
            }
        }
        for (bool binary : {true, false}) {
            const std::string path = dir + "/" + tag + (binary ? "binary.vtk" : "ascii.vtk");
            g->save_vtk(path, binary);
            report(same_bits(*g, tessera::Grid::load(path)), __LINE__, ("VTK round trip " + path).c_str());
        }
        for (tsr_endian endian : {tsr_endian{TSR_ENDIAN_LITTLE}, tsr_endian{TSR_ENDIAN_BIG}}) {
            const std::string path = dir + "/" + tag + (endian == TSR_ENDIAN_LITTLE ? "le.raw" : "be.raw");
            g->save_raw(path, endian);
            tessera::RawLayout layout(g->dims(), g->scalar_type());
            const std::array<double, 3> o = g->origin(), s = g->spacing();
            for (size_t a = 0; a < 3; ++a) {
                layout.origin[a] = o[a];
                layout.spacing[a] = s[a];
            }
            layout.endian = endian;
            report(same_bits(*g, tessera::Grid::load_raw(path, layout)), __LINE__, ("raw round trip " + path).c_str());
        }
    }
    // Loading a truncated copy fails with a parse error naming the file.
    {
        const std::string path = dir + "/f32_raw_attached.nrrd";
        std::ifstream in(path, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::string cut = dir + "/cut.nrrd";
        std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() - 7));
        EXPECT_THROW(tessera::Grid::load(cut), TSR_ERROR_PARSE, "cut.nrrd");
    }
    // An 8-bit grayscale PNG of a slice.
    {
        const tessera::Values v = ml.values();
        tessera::write_png_gray(dir + "/slice.png", 17, 17, v.data + 17 * 17 * 8, 0.0f, 1.0f);
        CHECK(file_exists(dir + "/slice.png"));
    }
}

void batch_equals_single() {
    std::printf("\n-- sample_batch equals sample\n");
    const tessera::Grid g = tessera::Grid::marschner_lobb(21);
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(-1.3, 1.3); // some points outside [-1, 1]^3
    std::vector<std::array<double, 3>> pts(20000);
    for (auto& p : pts) {
        p = {u(rng), u(rng), u(rng)};
    }
    pts[0] = {1.0, 1.0, 1.0};
    pts[1] = {-1.0, 0.0, 1.0};
    const tsr_outside modes[] = {TSR_OUTSIDE_CLAMP, TSR_OUTSIDE_CONSTANT, TSR_OUTSIDE_REPORT};
    const tsr_reconstruction recons[] = {TSR_RECON_NEAREST, TSR_RECON_LINEAR};
    for (tsr_reconstruction r : recons) {
        for (tsr_outside m : modes) {
            const tessera::SampleOptions opts(r, m, -3.5f);
            const tessera::BatchSamples b = g.sample_batch(pts, opts, true);
            bool same = b.values.size() == pts.size() && b.gradients.size() == pts.size() &&
                        b.inside.size() == pts.size();
            size_t outside = 0;
            for (size_t i = 0; same && i < pts.size(); ++i) {
                const tessera::Sample s = g.sample(pts[i], opts);
                same = same_sample(s, b.values[i], b.gradients[i], b.inside[i]);
                outside += s.inside ? 0u : 1u;
            }
            char what[128];
            std::snprintf(what, sizeof what, "recon %u outside %u: batch == single bit for bit, n_outside %zu",
                          r, m, b.n_outside);
            report(same && b.n_outside == outside && outside > 0 && outside < pts.size(), __LINE__, what);
        }
    }
    // Without gradients; the caller-buffer overload; thread-count independence.
    const tessera::SampleOptions lin = tessera::SampleOptions::linear();
    const tessera::BatchSamples nog = g.sample_batch(pts, lin, false);
    CHECK(nog.gradients.empty() && nog.values.size() == pts.size());
    std::vector<float> v1(pts.size()), v2(pts.size()), g1(3 * pts.size());
    tessera::set_num_threads(1);
    const size_t o1 = g.sample_batch(pts.front().data(), pts.size(), v1.data(), g1.data(), nullptr, lin);
    tessera::set_num_threads(2);
    CHECK(tessera::num_threads() == 2);
    const size_t o2 = g.sample_batch(pts.front().data(), pts.size(), v2.data(), nullptr, nullptr, lin);
    tessera::set_num_threads(0);
    CHECK(o1 == o2 && o1 == nog.n_outside && std::memcmp(v1.data(), v2.data(), v1.size() * sizeof(float)) == 0 &&
          std::memcmp(v1.data(), nog.values.data(), v1.size() * sizeof(float)) == 0);
    // Nothing is written when the batch fails.
    std::vector<std::array<double, 3>> bad = pts;
    bad[777][2] = std::nan("");
    std::vector<float> untouched(bad.size(), -1.0f);
    EXPECT_THROW(g.sample_batch(bad.front().data(), bad.size(), untouched.data()), TSR_ERROR_INVALID_ARGUMENT,
                 "point 777");
    bool all = true;
    for (float x : untouched) {
        all = all && x == -1.0f;
    }
    CHECK(all);
    CHECK(g.sample_batch({}, lin, true).values.empty());
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: cpp_wrapper <scratch directory>\n");
        return 2;
    }
    std::printf("cpp_wrapper: Tessera %s\n", tessera::version().c_str());
    try {
        raii_and_moves();
        exceptions();
        scalar_types_and_getters();
        round_trips(argv[1]);
        batch_equals_single();
    } catch (const tessera::Error& e) {
        report(false, __LINE__, "unexpected tessera::Error", std::string(e.status_name()) + ": " + e.what());
    }
    std::printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
