// tessera::SubdivEvaluator (bindings/cpp/tessera.hpp): evaluates the cube's
// limit corner (half the corner, by hand), throws tessera::Error with the
// C status on a bad ptex face, and moves its handle.
#include <tessera.hpp>

#include <cmath>
#include <cstdio>
#include <utility>

int main() {
    int failures = 0;
    auto expect = [&](bool ok, const char* what) {
        if (!ok) {
            std::printf("FAILED: %s\n", what);
            ++failures;
        }
    };
    std::vector<double> p(24);
    for (size_t i = 0; i < 8; ++i)
        for (size_t b = 0; b < 3; ++b) p[3 * i + b] = (i >> b & 1u) ? 1.0 : -1.0;
    const std::vector<size_t> offsets{0, 4, 8, 12, 16, 20, 24};
    const std::vector<uint32_t> cube{0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5};
    tessera::SubdivEvaluator ev(8, offsets, cube, p, 3);
    expect(ev.num_ptex_faces() == 6, "6 ptex faces");
    const tessera::LimitSamples s = ev.evaluate({0}, {0.0, 0.0});
    expect(std::fabs(s.values[0] + 0.5) < 1e-15 && std::fabs(s.values[2] + 0.5) < 1e-15, "limit corner");
    bool threw = false;
    try {
        (void)ev.evaluate({6}, {0.5, 0.5});
    } catch (const tessera::Error& e) {
        threw = e.status() == TSR_ERROR_INVALID_ARGUMENT;
    }
    expect(threw, "bad ptex face throws INVALID_ARGUMENT");
    tessera::SubdivEvaluator moved(std::move(ev));
    expect(moved.handle() != nullptr && ev.handle() == nullptr, "move transfers the handle");

    // Loop on a regular tetrahedron: each vertex's limit is v / 5.
    const std::vector<double> tp{1, 1, 1, 1, -1, -1, -1, 1, -1, -1, -1, 1};
    tessera::SubdivEvaluator loop = tessera::subdiv_evaluator_loop(4, {0, 3, 6, 9, 12},
                                                                   {0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3}, tp, 3);
    expect(loop.num_ptex_faces() == 4, "4 Loop ptex faces");
    const tessera::LimitSamples ls = loop.evaluate({1}, {0.0, 0.0});
    expect(std::fabs(ls.values[0] - 0.2) < 1e-15 && std::fabs(ls.values[1] - 0.2) < 1e-15, "Loop vertex limit");
    threw = false;
    try {
        (void)loop.evaluate({0}, {0.75, 0.5});
    } catch (const tessera::Error& e) {
        threw = e.status() == TSR_ERROR_INVALID_ARGUMENT;
    }
    expect(threw, "u + v > 1 throws INVALID_ARGUMENT");
    std::printf("%s\n", failures ? "failed" : "ok");
    return failures ? 1 : 0;
}
