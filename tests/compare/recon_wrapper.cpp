// recon_wrapper: exercises the reconstruction part of bindings/cpp/tessera.hpp
// (tessera::Kernel, KernelWeights, SamplerOptions, Sampler, bspline_coefficients,
// resample): kernel factories and their validation, RAII and moves, exceptions
// carrying the C status and message, 1D and 2D grids (axes of one sample),
// the interpolating B-spline's Hessian against finite differences of its
// gradient (and the gradient against finite differences of the value), batch
// equal to single points bit for bit for any thread count, the coefficients
// through the plain B-spline, and resampling round trips.
#include <tessera.hpp>

#include "wrapper_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

// Grid::values() borrows: on a temporary grid it would dangle (ASan found
// `for (float c : bspline_coefficients(fine).values())` reading freed
// samples), so it is deleted for rvalues.
template <class T, class = void>
struct has_values : std::false_type {};
template <class T>
struct has_values<T, std::void_t<decltype(std::declval<T>().values())>> : std::true_type {};
static_assert(has_values<tessera::Grid&>::value && has_values<const tessera::Grid&>::value &&
                  !has_values<tessera::Grid>::value,
              "Grid::values() must be callable on named grids only");

#define CHECK_DETAIL(cond, detail) report((cond), __LINE__, #cond, (detail))

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
}

template <class T, size_t N> bool same_bits(const std::array<T, N>& a, const std::array<T, N>& b) {
    return std::memcmp(a.data(), b.data(), sizeof(T) * N) == 0;
}

bool same_sample(const tessera::KernelSample& a, const tessera::KernelSample& b) {
    return std::memcmp(&a.value, &b.value, sizeof a.value) == 0 && same_bits(a.gradient, b.gradient) &&
           same_bits(a.hessian, b.hessian) && a.inside == b.inside;
}

// A smooth test volume with samples f(x, y, z) on the given lattice.
tessera::Grid smooth_grid(const std::array<size_t, 3>& dims, const std::array<double, 3>& origin,
                          const std::array<double, 3>& spacing) {
    std::vector<float> v(dims[0] * dims[1] * dims[2]);
    for (size_t k = 0; k < dims[2]; ++k) {
        for (size_t j = 0; j < dims[1]; ++j) {
            for (size_t i = 0; i < dims[0]; ++i) {
                const double x = origin[0] + static_cast<double>(i) * spacing[0];
                const double y = origin[1] + static_cast<double>(j) * spacing[1];
                const double z = origin[2] + static_cast<double>(k) * spacing[2];
                v[i + dims[0] * (j + dims[1] * k)] =
                    static_cast<float>(std::sin(1.3 * x) * std::cos(0.7 * y) + 0.25 * z * z - 0.1 * x * y);
            }
        }
    }
    return tessera::Grid::create(dims, origin, spacing, v);
}

void kernels() {
    std::printf("\n-- Kernel, KernelWeights, SamplerOptions\n");
    const tessera::Kernel def;
    CHECK(def.struct_size == sizeof(tsr_kernel) && def.type == TSR_KERNEL_KEYS && def.v == -0.5);
    const tessera::Kernel cr = tessera::Kernel::catmull_rom();
    const tessera::Kernel k5 = tessera::Kernel::keys(-0.5);
    const tessera::Kernel bc = tessera::Kernel::bc(0.0, 0.5);
    bool same = true;
    for (double a : {0.0, 0.1, 0.37, 0.5, 0.93, 1.0}) {
        const tessera::KernelWeights w1 = cr.weights(a), w2 = k5.weights(a), w3 = bc.weights(a);
        for (size_t i = 0; i < 4; ++i) {
            same = same && w1.value[i] == w2.value[i] && std::fabs(w1.value[i] - w3.value[i]) < 1e-15 &&
                   std::fabs(w1.first[i] - w3.first[i]) < 1e-14 && std::fabs(w1.second[i] - w3.second[i]) < 1e-13;
        }
    }
    CHECK(same);
    const tessera::KernelWeights half = cr.weights(0.5);
    CHECK((half.value == std::array<double, 4>{-0.0625, 0.5625, 0.5625, -0.0625}));
    const tessera::KernelWeights b0 = tessera::Kernel::b_spline().weights(0.0);
    CHECK(std::fabs(b0.value[0] - 1.0 / 6.0) < 1e-15 && std::fabs(b0.value[1] - 4.0 / 6.0) < 1e-15 &&
          std::fabs(b0.value[3]) < 1e-15);
    CHECK(tessera::Kernel::notch().b == 1.5 && tessera::Kernel::mitchell().c == 1.0 / 3.0);
    CHECK(tessera::Kernel::interpolating_bspline().type == TSR_KERNEL_INTERPOLATING_BSPLINE &&
          tessera::Kernel::linear().type == TSR_KERNEL_LINEAR && tessera::Kernel::nearest().type == TSR_KERNEL_NEAREST);
    CHECK(tessera::Kernel::preset(TSR_PRESET_MITCHELL).type == TSR_KERNEL_BC);
    {
        tsr_kernel raw = tsr_kernel_default();
        raw.type = TSR_KERNEL_BC;
        raw.b = 1.0;
        raw.c = 0.0;
        const tessera::Kernel wrapped(raw);
        CHECK(wrapped.weights(0.25).value == tessera::Kernel::b_spline().weights(0.25).value);
    }
    EXPECT_THROW(tessera::Kernel::keys(std::nan("")), TSR_ERROR_INVALID_ARGUMENT, "finite");
    EXPECT_THROW(tessera::Kernel::bc(HUGE_VAL, 0.0), TSR_ERROR_INVALID_ARGUMENT, "finite");
    EXPECT_THROW(tessera::Kernel::preset(99), TSR_ERROR_INVALID_ARGUMENT, "preset 99");
    EXPECT_THROW(cr.weights(1.5), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    EXPECT_THROW(cr.weights(-1e-9), TSR_ERROR_INVALID_ARGUMENT, "alpha");
    {
        tessera::Kernel bad = cr;
        bad.type = 77;
        EXPECT_THROW(bad.weights(0.5), TSR_ERROR_INVALID_ARGUMENT, "kernel type 77");
    }

    const tessera::SamplerOptions o;
    CHECK(o.struct_size == sizeof(tsr_sampler_options) && o.outside == TSR_OUTSIDE_CLAMP &&
          o.outside_value == 0.0f && o.evaluation == TSR_EVAL_DIRECT);
    const tessera::SamplerOptions c(TSR_OUTSIDE_CONSTANT, 2.5f, TSR_EVAL_LINEAR_FETCH);
    CHECK(c.outside == TSR_OUTSIDE_CONSTANT && c.outside_value == 2.5f && c.evaluation == TSR_EVAL_LINEAR_FETCH);
    const tessera::SamplerOptions lf = tessera::SamplerOptions::with_evaluation(TSR_EVAL_LINEAR_FETCH);
    CHECK(lf.outside == TSR_OUTSIDE_CLAMP && lf.evaluation == TSR_EVAL_LINEAR_FETCH);
}

void raii_and_errors() {
    std::printf("\n-- Sampler RAII, moves, errors\n");
    tessera::Grid g = tessera::Grid::marschner_lobb(9);
    tessera::Sampler a(g, tessera::Kernel::interpolating_bspline());
    tsr_sampler* raw = a.handle();
    CHECK(raw != nullptr && static_cast<bool>(a));
    CHECK(a.kernel().type == TSR_KERNEL_INTERPOLATING_BSPLINE);
    tessera::Sampler b = std::move(a);
    CHECK(a.handle() == nullptr && !a && b.handle() == raw && b.kernel().type == TSR_KERNEL_INTERPOLATING_BSPLINE);
    tessera::Sampler c;
    CHECK(!c);
    c = std::move(b);
    CHECK(c.handle() == raw && !b);
    EXPECT_THROW(b.sample({0.0, 0.0, 0.0}), TSR_ERROR_NULL_ARGUMENT, "sampler");
    EXPECT_THROW(b.sample_batch(std::vector<std::array<double, 3>>(3)), TSR_ERROR_NULL_ARGUMENT, "sampler");
    tsr_sampler* released = c.release();
    CHECK(released == raw && !c);
    tsr_sampler_free(released);
    {
        tessera::Sampler d(g); // Catmull-Rom by default
        CHECK(d.kernel().type == TSR_KERNEL_KEYS && d.kernel().v == -0.5);
        tessera::Sampler e(g, tessera::Kernel::linear());
        d = std::move(e); // releases d's handle
        CHECK(d.kernel().type == TSR_KERNEL_LINEAR && !e);
    }

    tessera::Grid empty;
    EXPECT_THROW(tessera::Sampler(empty, tessera::Kernel::catmull_rom()), TSR_ERROR_NULL_ARGUMENT, "grid");
    EXPECT_THROW(tessera::bspline_coefficients(empty), TSR_ERROR_NULL_ARGUMENT, "grid");
    tessera::Grid thin = smooth_grid({8, 3, 8}, {0, 0, 0}, {1, 1, 1});
    EXPECT_THROW(tessera::Sampler(thin, tessera::Kernel::catmull_rom()), TSR_ERROR_INVALID_ARGUMENT,
                 "axis 1 has 3 samples");
    tessera::Kernel nan_kernel;
    nan_kernel.v = std::nan("");
    EXPECT_THROW(tessera::Sampler(g, nan_kernel), TSR_ERROR_INVALID_ARGUMENT, "finite");
    tessera::Sampler cr(g, tessera::Kernel::catmull_rom());
    EXPECT_THROW(cr.sample({0.1, 0.2, 0.3}, {}, true), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    EXPECT_THROW(cr.sample({0.1, std::nan(""), 0.3}), TSR_ERROR_INVALID_ARGUMENT, "non-finite");
    EXPECT_THROW(cr.sample_batch({{0.1, 0.2, 0.3}}, {}, true, true), TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    tessera::Sampler ib(g, tessera::Kernel::interpolating_bspline());
    EXPECT_THROW(ib.sample({0.1, 0.2, 0.3}, tessera::SamplerOptions::with_evaluation(TSR_EVAL_LINEAR_FETCH), true),
                 TSR_ERROR_INVALID_ARGUMENT, "Hessian");
    {
        tessera::SamplerOptions bad;
        bad.evaluation = 42;
        EXPECT_THROW(ib.sample({0.1, 0.2, 0.3}, bad), TSR_ERROR_INVALID_ARGUMENT, "evaluation 42");
    }
    EXPECT_THROW(tessera::resample(g, tessera::Kernel(), {5, 5, 5}, {-1, -1, -1}, {0.5, 0.5, 0.5},
                                   tessera::SamplerOptions(TSR_OUTSIDE_REPORT)),
                 TSR_ERROR_INVALID_ARGUMENT, "outside");
    EXPECT_THROW(tessera::resample(g, tessera::Kernel(), {5, 0, 5}, {-1, -1, -1}, {0.5, 0.5, 0.5}),
                 TSR_ERROR_INVALID_ARGUMENT, "axis 1 is 0");

    // The sampler shares the samples: the Grid may go first.
    std::vector<std::array<double, 3>> pts{{0.1, 0.2, 0.3}, {-0.7, 0.5, 0.9}, {0.99, -0.99, 0.0}};
    tessera::KernelBatchSamples before, after;
    tessera::Sampler outliving;
    {
        tessera::Grid local = tessera::Grid::marschner_lobb(12);
        outliving = tessera::Sampler(local, tessera::Kernel::interpolating_bspline());
        before = outliving.sample_batch(pts, {}, true, true);
    }
    after = outliving.sample_batch(pts, {}, true, true);
    CHECK(before.values == after.values && before.gradients == after.gradients && before.hessians == after.hessians);
}

void one_and_two_d() {
    std::printf("\n-- 1D and 2D grids (axes of one sample)\n");
    // 1D along x: 20 samples, Catmull-Rom against the weights applied by hand.
    const std::array<size_t, 3> d1{20, 1, 1};
    const std::array<double, 3> o1{-1.0, 2.0, 3.0}, s1{0.25, 1.0, 1.0};
    tessera::Grid line = smooth_grid(d1, o1, s1);
    const tessera::Values lv = line.values();
    const tessera::Kernel cr = tessera::Kernel::catmull_rom();
    tessera::Sampler sl(line, cr);
    double worst = 0.0, worst_grad = 0.0;
    bool flags = true, inactive_zero = true;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> ux(o1[0], o1[0] + 19 * s1[0]);
    for (int n = 0; n < 2000; ++n) {
        const double x = ux(rng);
        const double t = (x - o1[0]) / s1[0];
        const double cell = std::min(std::floor(t), 18.0);
        const tessera::KernelWeights w = cr.weights(t - cell);
        double ref = 0.0, dref = 0.0;
        for (int o = 0; o < 4; ++o) {
            const long i = std::clamp(static_cast<long>(cell) + o - 1, 0L, 19L);
            ref += w.value[static_cast<size_t>(o)] * static_cast<double>(lv[static_cast<size_t>(i)]);
            dref += w.first[static_cast<size_t>(o)] * static_cast<double>(lv[static_cast<size_t>(i)]) / s1[0];
        }
        const tessera::KernelSample s = sl.sample({x, o1[1], o1[2]});
        worst = std::max(worst, std::fabs(static_cast<double>(s.value) - ref));
        worst_grad = std::max(worst_grad, std::fabs(static_cast<double>(s.gradient[0]) - dref));
        flags = flags && s.inside;
        inactive_zero = inactive_zero && s.gradient[1] == 0.0f && s.gradient[2] == 0.0f;
        // Off the line on an inactive axis: outside (clamped back onto it).
        const tessera::KernelSample off = sl.sample({x, o1[1] + 0.5, o1[2]});
        flags = flags && !off.inside && off.value == s.value;
    }
    CHECK_DETAIL(worst <= 2e-7 && worst_grad <= 2e-6, fmt("1D value error %.3g, gradient error %.3g", worst, worst_grad));
    CHECK(flags && inactive_zero);

    // 2D in the yz plane (x has one sample): the interpolating B-spline
    // reproduces the samples and its Hessian has no x components.
    const std::array<size_t, 3> d2{1, 14, 11};
    const std::array<double, 3> o2{0.5, 0.0, -1.0}, s2{1.0, 0.2, 0.3};
    tessera::Grid plane = smooth_grid(d2, o2, s2);
    const tessera::Values pv = plane.values();
    tessera::Sampler sp(plane, tessera::Kernel::interpolating_bspline());
    double repro = 0.0;
    bool zero_x = true;
    for (size_t k = 0; k < d2[2]; ++k) {
        for (size_t j = 0; j < d2[1]; ++j) {
            const tessera::KernelSample s = sp.sample(
                {o2[0], o2[1] + static_cast<double>(j) * s2[1], o2[2] + static_cast<double>(k) * s2[2]}, {}, true);
            repro = std::max(repro, std::fabs(static_cast<double>(s.value - pv[j + d2[1] * k])));
            zero_x = zero_x && s.inside && s.gradient[0] == 0.0f && s.hessian[0] == 0.0f && s.hessian[1] == 0.0f &&
                     s.hessian[2] == 0.0f;
        }
    }
    CHECK_DETAIL(repro <= 1e-6 && zero_x, fmt("2D reproduction error %.3g", repro));

    // 2D in the xy plane with Catmull-Rom equals the 3D result of the same
    // plane stacked 4 times along z (the z weights are then a partition of unity
    // on equal samples; exact up to rounding).
    const std::array<size_t, 3> d3{9, 8, 1};
    const std::array<double, 3> o3{0.0, 0.0, 0.0}, s3{0.5, 0.5, 1.0};
    tessera::Grid xy = smooth_grid(d3, o3, s3);
    const tessera::Values xv = xy.values();
    std::vector<float> stacked;
    for (int c = 0; c < 4; ++c) stacked.insert(stacked.end(), xv.begin(), xv.end());
    tessera::Grid vol = tessera::Grid::create<float>({9, 8, 4}, o3, s3, stacked);
    tessera::Sampler s2d(xy, cr), s3d(vol, cr);
    double diff = 0.0;
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int n = 0; n < 500; ++n) {
        const double x = 4.0 * u01(rng), y = 3.5 * u01(rng);
        diff = std::max(diff, std::fabs(static_cast<double>(s2d.sample({x, y, 0.0}).value -
                                                            s3d.sample({x, y, 1.5 * u01(rng)}).value)));
    }
    CHECK_DETAIL(diff <= 1e-6, fmt("2D vs stacked 3D: %.3g", diff));
}

void derivatives() {
    std::printf("\n-- interpolating B-spline: Hessian vs finite differences of the gradient\n");
    tessera::Grid g = tessera::Grid::marschner_lobb(24);
    const std::array<double, 3> origin = g.origin(), spacing = g.spacing();
    const std::array<size_t, 3> dims = g.dims();
    tessera::Sampler s(g, tessera::Kernel::interpolating_bspline());
    // Inside one cell the spline, and so each gradient component, is a
    // polynomial of degree <= 3 in each variable, and the 4-point difference
    // (8(f(+h) - f(-h)) - (f(+2h) - f(-2h)))/12h is exact for cubics. So with
    // stencils that stay inside the cell (alpha in [0.25, 0.75], 2h = 0.2
    // voxel) only float rounding remains: the outputs are floats,
    // |error| <= u |output| each, u = 2^-24.
    const double h = 0.1 * spacing[0];
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> frac(0.25, 0.75);
    double max_h = 0.0, max_g = 0.0, max_f = 0.0, err_h = 0.0, err_g = 0.0, asym = 0.0;
    const size_t idx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}}; // xx xy xz yy yz zz
    for (int n = 0; n < 500; ++n) {
        std::array<double, 3> p{};
        for (size_t a = 0; a < 3; ++a) {
            const double cell = static_cast<double>(rng() % (dims[a] - 1));
            p[a] = origin[a] + (cell + frac(rng)) * spacing[a];
        }
        const tessera::KernelSample c = s.sample(p, {}, true);
        max_f = std::max(max_f, std::fabs(static_cast<double>(c.value)));
        std::array<std::array<double, 3>, 3> fd{}; // fd[a][b] = d(g_b)/d(x_a)
        for (size_t a = 0; a < 3; ++a) {
            std::array<double, 3> m1 = p, p1 = p, m2 = p, p2 = p;
            m1[a] -= h;
            p1[a] += h;
            m2[a] -= 2 * h;
            p2[a] += 2 * h;
            const tessera::KernelSample sm1 = s.sample(m1), sp1 = s.sample(p1);
            const tessera::KernelSample sm2 = s.sample(m2), sp2 = s.sample(p2);
            auto five_point = [&](float fp1, float fm1, float fp2, float fm2) {
                return (8.0 * (static_cast<double>(fp1) - static_cast<double>(fm1)) -
                        (static_cast<double>(fp2) - static_cast<double>(fm2))) /
                       (12.0 * h);
            };
            const double fd_value = five_point(sp1.value, sm1.value, sp2.value, sm2.value);
            err_g = std::max(err_g, std::fabs(fd_value - static_cast<double>(c.gradient[a])));
            max_g = std::max(max_g, std::fabs(static_cast<double>(c.gradient[a])));
            for (size_t b = 0; b < 3; ++b) {
                fd[a][b] = five_point(sp1.gradient[b], sm1.gradient[b], sp2.gradient[b], sm2.gradient[b]);
                const double hv = static_cast<double>(c.hessian[idx[a][b]]);
                err_h = std::max(err_h, std::fabs(fd[a][b] - hv));
                max_h = std::max(max_h, std::fabs(hv));
            }
        }
        // The Hessian is symmetric: d(g_b)/dx_a and d(g_a)/dx_b agree.
        for (size_t a = 0; a < 3; ++a) {
            for (size_t b = a + 1; b < 3; ++b) asym = std::max(asym, std::fabs(fd[a][b] - fd[b][a]));
        }
    }
    // Rounding only: 18 float outputs (weights 8, 8, 1, 1) over 12h, plus the
    // Hessian's (gradient's) own rounding, u |H| (u |g|).
    // A factor 2 covers the neighbours' slightly larger magnitudes and the
    // double accumulation.
    const double u = std::ldexp(1.0, -24);
    const double tol_h = 2.0 * (u * 18.0 * max_g / (12.0 * h) + u * max_h);
    const double tol_g = 2.0 * (u * 18.0 * max_f / (12.0 * h) + u * max_g);
    CHECK_DETAIL(err_h <= tol_h, fmt("max |FD(gradient) - Hessian| = %.4g, tolerance %.4g (max |H| %.4g)", err_h,
                                     tol_h, max_h));
    CHECK_DETAIL(err_g <= tol_g, fmt("max |FD(value) - gradient| = %.4g, tolerance %.4g (max |g| %.4g)", err_g, tol_g,
                                     max_g));
    CHECK_DETAIL(asym <= tol_h, fmt("max |d(g_b)/dx_a - d(g_a)/dx_b| = %.4g, tolerance %.4g", asym, tol_h));

    // Across cells the Hessian is continuous (C2): at a knot, the one-sided
    // differences of the gradient agree with it to O(h) (the third derivative
    // jumps there); this is only printed.
    {
        const std::array<double, 3> knot{origin[0] + 11.0 * spacing[0], 0.1, -0.2};
        const double e = 1e-4 * spacing[0];
        const tessera::KernelSample at = s.sample(knot, {}, true);
        const tessera::KernelSample lo = s.sample({knot[0] - e, knot[1], knot[2]}, {}, true);
        const tessera::KernelSample hi = s.sample({knot[0] + e, knot[1], knot[2]}, {}, true);
        std::printf("  H_xx at a knot: %.6g, just below %.6g, just above %.6g (continuous)\n",
                    static_cast<double>(at.hessian[0]), static_cast<double>(lo.hessian[0]),
                    static_cast<double>(hi.hessian[0]));
        CHECK(std::fabs(static_cast<double>(lo.hessian[0] - hi.hessian[0])) <= 1e-3 * max_h);
    }

    // The plain B-spline's Hessian is available too; Catmull-Rom's is not (C1).
    tessera::Sampler bs(g, tessera::Kernel::b_spline());
    const tessera::KernelSample b = bs.sample({0.1, 0.2, 0.3}, {}, true);
    CHECK(b.inside && (b.hessian[0] != 0.0f || b.hessian[3] != 0.0f));
}

void batches_and_threads() {
    std::printf("\n-- sample_batch equals sample, for any thread count and evaluation\n");
    tessera::Grid g = tessera::Grid::marschner_lobb(17);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.1, 1.1); // some points outside
    std::vector<std::array<double, 3>> pts(3000);
    for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
    for (const tessera::Kernel& k : {tessera::Kernel::catmull_rom(), tessera::Kernel::interpolating_bspline(),
                                     tessera::Kernel::mitchell(), tessera::Kernel::linear()}) {
        tessera::Sampler s(g, k);
        const bool c2 = k.type == TSR_KERNEL_INTERPOLATING_BSPLINE;
        const tsr_outside modes[] = {TSR_OUTSIDE_CLAMP, TSR_OUTSIDE_CONSTANT, TSR_OUTSIDE_REPORT};
        for (tsr_outside mode : modes) {
            const tessera::SamplerOptions o(mode, -2.0f);
            tessera::set_num_threads(1);
            const tessera::KernelBatchSamples b1 = s.sample_batch(pts, o, true, c2);
            tessera::set_num_threads(2);
            const tessera::KernelBatchSamples b2 = s.sample_batch(pts, o, true, c2);
            bool same = std::memcmp(b1.values.data(), b2.values.data(), pts.size() * sizeof(float)) == 0 &&
                        b1.gradients.size() == pts.size() && b1.hessians.size() == (c2 ? pts.size() : 0u) &&
                        b1.n_outside == b2.n_outside && b1.n_outside > 0 && b1.inside == b2.inside;
            for (size_t i = 0; i < pts.size(); ++i) {
                const tessera::KernelSample one = s.sample(pts[i], o, c2);
                tessera::KernelSample from_batch;
                from_batch.value = b1.values[i];
                from_batch.gradient = b1.gradients[i];
                if (c2) from_batch.hessian = b1.hessians[i];
                from_batch.inside = b1.inside[i] != 0;
                // NaN (report mode) compares by bits.
                same = same && same_sample(one, from_batch) && same_bits(b1.gradients[i], b2.gradients[i]);
            }
            CHECK_DETAIL(same, std::string("kernel type ") + std::to_string(k.type) + ", outside mode " +
                                   std::to_string(mode));
        }
    }
    tessera::set_num_threads(0);

    // Pointer overload with NULL optional outputs; linear fetches match direct.
    tessera::Sampler s(g, tessera::Kernel::catmull_rom());
    std::vector<double> flat;
    for (const auto& p : pts) flat.insert(flat.end(), p.begin(), p.end());
    std::vector<float> direct(pts.size()), fetched(pts.size());
    const size_t out1 = s.sample_batch(flat.data(), pts.size(), direct.data());
    const size_t out2 = s.sample_batch(flat.data(), pts.size(), fetched.data(), nullptr, nullptr, nullptr,
                                       tessera::SamplerOptions::with_evaluation(TSR_EVAL_LINEAR_FETCH));
    double worst = 0.0;
    for (size_t i = 0; i < pts.size(); ++i) {
        worst = std::max(worst, std::fabs(static_cast<double>(direct[i] - fetched[i])));
    }
    CHECK_DETAIL(out1 == out2 && out1 > 0 && worst <= 1e-5, fmt("linear fetch vs direct: %.3g", worst));
    CHECK(s.sample_batch(std::vector<std::array<double, 3>>{}).values.empty());
}

void coefficients_and_resampling() {
    std::printf("\n-- bspline_coefficients, resample round trips\n");
    tessera::Grid g = tessera::Grid::marschner_lobb(21);
    const std::array<size_t, 3> dims = g.dims();
    const std::array<double, 3> origin = g.origin(), spacing = g.spacing();
    const tessera::Values src = g.values();

    // The coefficients under the plain B-spline are the interpolating B-spline,
    // bit for bit wherever no tap reaches past the border (the plain sampler
    // clamps tap indices, the interpolating one mirrors them).
    tessera::Grid coef = tessera::bspline_coefficients(g);
    CHECK(coef.dims() == dims && coef.origin() == origin && coef.spacing() == spacing &&
          coef.scalar_type() == TSR_SCALAR_F32);
    tessera::Sampler via_coef(coef, tessera::Kernel::b_spline()), ib(g, tessera::Kernel::interpolating_bspline());
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.0 + 2.0 * spacing[0], 1.0 - 2.0 * spacing[0]);
    bool same = true;
    for (int n = 0; n < 2000; ++n) {
        const std::array<double, 3> p{u(rng), u(rng), u(rng)};
        same = same && same_sample(via_coef.sample(p, {}, true), ib.sample(p, {}, true));
    }
    CHECK(same);
    double cmax = 0.0;
    for (float c : coef.values()) cmax = std::max(cmax, std::fabs(static_cast<double>(c)));

    // Onto its own lattice: an interpolating kernel returns the samples.
    for (const tessera::Kernel& k : {tessera::Kernel::catmull_rom(), tessera::Kernel::linear(),
                                     tessera::Kernel::nearest(), tessera::Kernel::interpolating_bspline()}) {
        tessera::Grid r = tessera::resample(g, k, dims, origin, spacing);
        const tessera::Values rv = r.values();
        double worst = 0.0;
        for (size_t i = 0; i < rv.size; ++i) worst = std::max(worst, std::fabs(static_cast<double>(rv[i] - src[i])));
        // Exact for the cubics of compact support; the B-spline's float
        // coefficients allow 2 u max|c|.
        const double tol = k.type == TSR_KERNEL_INTERPOLATING_BSPLINE ? 2.0 * std::ldexp(1.0, -24) * cmax : 0.0;
        CHECK_DETAIL(r.dims() == dims && r.scalar_type() == TSR_SCALAR_F32 && worst <= tol,
                     std::string("kernel type ") + std::to_string(k.type) + fmt(": max error %.3g (allowed %.3g)", worst, tol));
    }

    // Coarse -> fine (2x) -> coarse with the interpolating B-spline: the fine
    // lattice contains the coarse vertices, so the round trip returns the
    // samples up to the float coefficients of both splines.
    const std::array<size_t, 3> fine_dims{2 * dims[0] - 1, 2 * dims[1] - 1, 2 * dims[2] - 1};
    const std::array<double, 3> fine_spacing{spacing[0] / 2, spacing[1] / 2, spacing[2] / 2};
    const tessera::Kernel ibk = tessera::Kernel::interpolating_bspline();
    tessera::Grid fine = tessera::resample(g, ibk, fine_dims, origin, fine_spacing);
    CHECK(fine.dims() == fine_dims && fine.spacing() == fine_spacing && fine.origin() == origin);
    tessera::Grid back = tessera::resample(fine, ibk, dims, origin, spacing);
    double fine_cmax = 0.0;
    const tessera::Grid fine_coefficients = tessera::bspline_coefficients(fine);
    for (float c : fine_coefficients.values()) fine_cmax = std::max(fine_cmax, std::fabs(static_cast<double>(c)));
    double worst = 0.0;
    const tessera::Values bv = back.values();
    for (size_t i = 0; i < bv.size; ++i) worst = std::max(worst, std::fabs(static_cast<double>(bv[i] - src[i])));
    const double tol = 2.0 * std::ldexp(1.0, -24) * (cmax + fine_cmax) + std::ldexp(1.0, -24);
    CHECK_DETAIL(worst <= tol, fmt("round trip max error %.3g (allowed %.3g)", worst, tol));
    // Fine samples at the coarse vertices are the coarse spline's values there.
    tessera::Sampler fs(fine, tessera::Kernel::nearest());
    double at_vertices = 0.0;
    for (size_t k = 0; k < dims[2]; k += 5) {
        for (size_t j = 0; j < dims[1]; j += 3) {
            for (size_t i = 0; i < dims[0]; ++i) {
                const std::array<double, 3> p{origin[0] + static_cast<double>(i) * spacing[0],
                                              origin[1] + static_cast<double>(j) * spacing[1],
                                              origin[2] + static_cast<double>(k) * spacing[2]};
                at_vertices = std::max(at_vertices, std::fabs(static_cast<double>(
                                                        fs.sample(p).value - src[i + dims[0] * (j + dims[1] * k)])));
            }
        }
    }
    CHECK_DETAIL(at_vertices <= 2.0 * std::ldexp(1.0, -24) * cmax, fmt("fine samples at coarse vertices: %.3g", at_vertices));

    // Outside the domain: constant mode gives its value, clamp the border's.
    const std::array<size_t, 3> wide_dims{5, 1, 1};
    const std::array<double, 3> wide_origin{-3.0, 0.0, 0.0}, wide_spacing{1.5, 1.0, 1.0};
    tessera::Grid wide = tessera::resample(g, tessera::Kernel(), wide_dims, wide_origin, wide_spacing,
                                           tessera::SamplerOptions(TSR_OUTSIDE_CONSTANT, 7.0f));
    const tessera::Values wv = wide.values();
    tessera::Sampler crs(g);
    CHECK(wv[0] == 7.0f && wv[1] == 7.0f && wv[3] == 7.0f && wv[4] == 7.0f && wv[2] == crs.sample({0.0, 0.0, 0.0}).value);
    tessera::Grid clamped = tessera::resample(g, tessera::Kernel(), wide_dims, wide_origin, wide_spacing);
    CHECK(clamped.values()[0] == crs.sample({-1.0, 0.0, 0.0}).value &&
          clamped.values()[4] == crs.sample({1.0, 0.0, 0.0}).value);
}

} // namespace

int main() {
    std::printf("recon_wrapper: Tessera %s (C++ wrapper, reconstruction)\n", tessera::version().c_str());
    kernels();
    raii_and_errors();
    one_and_two_d();
    derivatives();
    batches_and_threads();
    coefficients_and_resampling();
    std::printf("\n%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
