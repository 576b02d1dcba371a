/**
 * @file tessera.hpp
 * @brief Header-only C++17 RAII wrapper over the Tessera C ABI (tessera.h).
 *
 * Every C status other than TSR_OK becomes a tessera::Error exception that
 * carries the status and the message of tsr_last_error_message(). Handles are
 * owned by move-only classes that release them in their destructors.
 *
 * @code
 *   tessera::Grid g = tessera::Grid::marschner_lobb(41);
 *   tessera::Sample s = g.sample({0.1, 0.2, 0.3});
 *   std::cout << s.value << "\n";
 * @endcode
 */
#ifndef TESSERA_HPP
#define TESSERA_HPP

#include "tessera.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace tessera {

/// A failed Tessera call: the C status and the library's message.
class Error : public std::runtime_error {
public:
    /// Creates an error for `status` with `message` (what()).
    Error(tsr_status status, const std::string& message)
        : std::runtime_error(message), status_(status) {}

    /// The C status code (never TSR_OK).
    tsr_status status() const noexcept { return status_; }

    /// The status' static name, e.g. "TSR_ERROR_PARSE".
    const char* status_name() const noexcept {
        return tsr_status_string(static_cast<uint32_t>(status_));
    }

private:
    tsr_status status_;
};

/// Throws tessera::Error unless `status` is TSR_OK. The message is read from
/// tsr_last_error_message() on the calling thread (the status name if empty).
inline void check(tsr_status status) {
    if (status == TSR_OK) {
        return;
    }
    const char* message = tsr_last_error_message();
    if (message == nullptr || message[0] == '\0') {
        message = tsr_status_string(static_cast<uint32_t>(status));
    }
    throw Error(status, message);
}

/// The library version string, e.g. "0.1.0".
inline std::string version() { return tsr_version_string(); }

/// The library's C ABI version (compare with TSR_ABI_VERSION).
inline uint32_t abi_version() noexcept { return tsr_abi_version(); }

/// True when the loaded library implements the ABI this header was built for.
inline bool abi_compatible() noexcept { return tsr_abi_version() == TSR_ABI_VERSION; }

/// Sets the process-wide number of worker threads (0: one per core).
inline void set_num_threads(uint32_t threads) { check(tsr_set_num_threads(threads)); }

/// The number of worker threads Tessera's parallel functions use.
inline uint32_t num_threads() noexcept { return tsr_get_num_threads(); }

/// Sampling options: a tsr_sample_options initialised from
/// tsr_sample_options_default() (trilinear, clamp), so it can be passed
/// wherever the C struct is expected.
struct SampleOptions : tsr_sample_options {
    /// The library defaults (trilinear, clamp to the border).
    SampleOptions() : tsr_sample_options(tsr_sample_options_default()) {}

    /// Defaults with the given reconstruction (TSR_RECON_*), outside mode
    /// (TSR_OUTSIDE_*) and outside value.
    explicit SampleOptions(tsr_reconstruction recon, tsr_outside out = TSR_OUTSIDE_CLAMP,
                           float out_value = 0.0f)
        : SampleOptions() {
        reconstruction = recon;
        outside = out;
        outside_value = out_value;
    }

    /// Nearest-sample reconstruction, clamped at the border.
    static SampleOptions nearest() { return SampleOptions(TSR_RECON_NEAREST); }

    /// Trilinear reconstruction, clamped at the border.
    static SampleOptions linear() { return SampleOptions(TSR_RECON_LINEAR); }
};

/// The library's default sampling options.
inline SampleOptions default_sample_options() { return SampleOptions(); }

/// NRRD output options, initialised from tsr_nrrd_write_options_default()
/// (raw encoding, attached header).
struct NrrdWriteOptions : tsr_nrrd_write_options {
    /// The library defaults.
    NrrdWriteOptions() : tsr_nrrd_write_options(tsr_nrrd_write_options_default()) {}

    /// Defaults with the given encoding (TSR_NRRD_*) and detached flag.
    explicit NrrdWriteOptions(tsr_nrrd_encoding enc, bool detach = false)
        : NrrdWriteOptions() {
        encoding = enc;
        detached = detach ? 1u : 0u;
    }
};

/// Layout of a headerless raw file, initialised from tsr_raw_layout_default()
/// (float, little endian, no header, origin 0, spacing 1; dims must be set).
struct RawLayout : tsr_raw_layout {
    /// The library defaults.
    RawLayout() : tsr_raw_layout(tsr_raw_layout_default()) {}

    /// Defaults with the given dims and scalar type (TSR_SCALAR_*).
    RawLayout(const std::array<size_t, 3>& d, tsr_scalar_type type) : RawLayout() {
        for (size_t a = 0; a < 3; ++a) {
            dims[a] = d[a];
        }
        scalar_type = type;
    }
};

/// A value reconstructed at one point.
struct Sample {
    float value = 0.0f;                    ///< Reconstructed value.
    std::array<float, 3> gradient{};       ///< Gradient, value per world unit.
    bool inside = false;                   ///< Whether the point is in the closed domain.
};

/// Results of Grid::sample_batch, one entry per point.
struct BatchSamples {
    std::vector<float> values;                   ///< Reconstructed values.
    std::vector<std::array<float, 3>> gradients; ///< Gradients (empty unless requested).
    std::vector<uint8_t> inside;                 ///< 1 inside the domain, 0 outside.
    size_t n_outside = 0;                        ///< Number of points outside the domain.
};

/// Where a point lies in a grid (see tsr_grid_locate).
struct Location {
    std::array<size_t, 3> cell{};  ///< Lowest corner of the cell (valid when inside).
    std::array<double, 3> alpha{}; ///< Fractional position in the cell (valid when inside).
    bool inside = false;           ///< Whether the point is in the closed domain.
};

/// The analytic Marschner–Lobb signal and its gradient at a point.
struct AnalyticSample {
    double value = 0.0;               ///< rho(p).
    std::array<double, 3> gradient{}; ///< grad rho(p).
};

/// Borrowed, read-only view of a grid's samples (x-fastest), valid while the
/// grid that produced it is alive.
struct Values {
    const float* data = nullptr; ///< First sample.
    size_t size = 0;             ///< Number of samples.

    const float* begin() const noexcept { return data; }
    const float* end() const noexcept { return data + size; }
    float operator[](size_t i) const noexcept { return data[i]; }
};

/// Evaluates the analytic Marschner–Lobb signal (f_M = 6, alpha = 0.25).
inline AnalyticSample marschner_lobb_eval(const std::array<double, 3>& p) {
    AnalyticSample s;
    check(tsr_marschner_lobb_eval(p.data(), &s.value, s.gradient.data()));
    return s;
}

/// Writes a float image as an 8-bit grayscale PNG, mapping [lo, hi] onto 0..255.
inline void write_png_gray(const std::string& path, size_t width, size_t height,
                           const float* pixels, float lo, float hi) {
    check(tsr_image_write_png_gray(path.c_str(), width, height, pixels, lo, hi));
}

namespace detail {
template <class T> struct scalar_type_of {
    static_assert(sizeof(T) == 0, "Tessera grids take float, uint8_t, uint16_t or int16_t samples");
};
template <> struct scalar_type_of<float> { static constexpr tsr_scalar_type value = TSR_SCALAR_F32; };
template <> struct scalar_type_of<uint8_t> { static constexpr tsr_scalar_type value = TSR_SCALAR_U8; };
template <> struct scalar_type_of<uint16_t> { static constexpr tsr_scalar_type value = TSR_SCALAR_U16; };
template <> struct scalar_type_of<int16_t> { static constexpr tsr_scalar_type value = TSR_SCALAR_I16; };

static_assert(sizeof(std::array<double, 3>) == 3 * sizeof(double), "array<double,3> must be packed");
static_assert(sizeof(std::array<float, 3>) == 3 * sizeof(float), "array<float,3> must be packed");

/// The move-only ownership of one C handle, shared by every wrapper class:
/// `T` is the handle type, `Free` its `tsr_*_free`. Moving transfers the
/// handle (the source becomes empty); the destructor releases it.
template <class T, void (*Free)(T*)>
class Handle {
public:
    /// Empty (no handle).
    Handle() noexcept = default;
    /// Takes ownership of `handle` (may be NULL).
    explicit Handle(T* handle) noexcept : handle_(handle) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept : handle_(other.release()) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            Free(handle_);
            handle_ = other.release();
        }
        return *this;
    }
    ~Handle() { Free(handle_); }

    /// The C handle, still owned by this object (NULL when empty).
    T* handle() const noexcept { return handle_; }
    /// Gives up ownership: returns the handle (release it with its tsr_*_free).
    T* release() noexcept { return std::exchange(handle_, nullptr); }
    /// Whether this object holds a handle.
    explicit operator bool() const noexcept { return handle_ != nullptr; }

protected:
    T* handle_ = nullptr;
};
} // namespace detail

/// An owned, immutable regular grid (tsr_grid*). Move-only; the handle is
/// released in the destructor. Const methods may be called concurrently.
/// Methods on an empty (moved-from) Grid throw Error(TSR_ERROR_NULL_ARGUMENT).
class Grid : public detail::Handle<tsr_grid, tsr_grid_free> {
public:
    /// An empty grid (no handle).
    Grid() noexcept = default;

    /// Takes ownership of `handle` (may be NULL).
    explicit Grid(tsr_grid* handle) noexcept : Handle(handle) {}

    /// Copies `count` samples of type T (float, uint8_t, uint16_t or int16_t),
    /// x-fastest; `count` must equal dims[0]·dims[1]·dims[2].
    template <class T>
    static Grid create(const std::array<size_t, 3>& dims, const std::array<double, 3>& origin,
                       const std::array<double, 3>& spacing, const T* data, size_t count) {
        tsr_grid* g = nullptr;
        check(tsr_grid_create(dims.data(), origin.data(), spacing.data(),
                              detail::scalar_type_of<T>::value, data, count, &g));
        return Grid(g);
    }

    /// As create(dims, origin, spacing, data, count) with a vector's contents.
    template <class T>
    static Grid create(const std::array<size_t, 3>& dims, const std::array<double, 3>& origin,
                       const std::array<double, 3>& spacing, const std::vector<T>& data) {
        return create(dims, origin, spacing, data.data(), data.size());
    }

    /// The Marschner–Lobb signal sampled on n³ vertices spanning [-1, 1]³.
    static Grid marschner_lobb(size_t n) {
        tsr_grid* g = nullptr;
        check(tsr_grid_create_marschner_lobb(n, &g));
        return Grid(g);
    }

    /// Loads NRRD (.nrrd, .nhdr) or VTK legacy structured points (.vtk).
    static Grid load(const std::string& path) {
        tsr_grid* g = nullptr;
        check(tsr_grid_load(path.c_str(), &g));
        return Grid(g);
    }

    /// Loads a headerless raw volume described by `layout`.
    static Grid load_raw(const std::string& path, const tsr_raw_layout& layout) {
        tsr_grid* g = nullptr;
        check(tsr_grid_load_raw(path.c_str(), &layout, &g));
        return Grid(g);
    }

    /// Sample counts (nx, ny, nz).
    std::array<size_t, 3> dims() const {
        std::array<size_t, 3> d{};
        check(tsr_grid_dims(handle_, d.data()));
        return d;
    }

    /// Position of sample (0, 0, 0), world units.
    std::array<double, 3> origin() const {
        std::array<double, 3> o{};
        check(tsr_grid_origin(handle_, o.data()));
        return o;
    }

    /// Distance between neighbouring samples, world units.
    std::array<double, 3> spacing() const {
        std::array<double, 3> s{};
        check(tsr_grid_spacing(handle_, s.data()));
        return s;
    }

    /// The type the samples were created or read as (TSR_SCALAR_*).
    tsr_scalar_type scalar_type() const {
        tsr_scalar_type t = 0;
        check(tsr_grid_scalar_type(handle_, &t));
        return t;
    }

    /// Borrows the samples as floats; valid while this grid holds its handle.
    Values values() const& {
        Values v;
        check(tsr_grid_values(handle_, &v.data, &v.size));
        return v;
    }
    /// A temporary grid's samples would dangle before use (as in
    /// `for (float v : resample(...).values())`): name the grid first.
    Values values() && = delete;

    /// Locates a world point: its cell and fractional position when inside.
    Location locate(const std::array<double, 3>& p) const {
        Location l;
        uint8_t inside = 0;
        check(tsr_grid_locate(handle_, p.data(), l.cell.data(), l.alpha.data(), &inside));
        l.inside = inside != 0;
        return l;
    }

    /// Samples one world point (value, gradient, inside flag).
    Sample sample(const std::array<double, 3>& p, const SampleOptions& options = {}) const {
        Sample s;
        uint8_t inside = 0;
        check(tsr_grid_sample(handle_, &options, p.data(), &s.value, s.gradient.data(), &inside));
        s.inside = inside != 0;
        return s;
    }

    /// Samples many points in parallel; gradients are filled only when
    /// `with_gradients` is true. Deterministic whatever the thread count.
    BatchSamples sample_batch(const std::vector<std::array<double, 3>>& points,
                              const SampleOptions& options = {},
                              bool with_gradients = false) const {
        const size_t n = points.size();
        BatchSamples r;
        r.values.resize(n);
        r.inside.resize(n);
        if (with_gradients) {
            r.gradients.resize(n);
        }
        r.n_outside = sample_batch(points.empty() ? nullptr : points.front().data(), n,
                                   r.values.data(),
                                   with_gradients && n > 0 ? r.gradients.front().data() : nullptr,
                                   r.inside.data(), options);
        return r;
    }

    /// Samples `n` points (3n doubles, x y z interleaved) into caller buffers:
    /// `values` (n floats, required), `gradients` (3n floats or NULL), `inside`
    /// (n bytes or NULL). Returns the number of points outside the domain.
    /// Nothing is written when it throws.
    size_t sample_batch(const double* points, size_t n, float* values, float* gradients = nullptr,
                        uint8_t* inside = nullptr, const SampleOptions& options = {}) const {
        size_t n_outside = 0;
        check(tsr_grid_sample_batch(handle_, &options, points, n, values, gradients, inside,
                                    &n_outside));
        return n_outside;
    }

    /// Saves as NRRD (in the grid's scalar type, little endian).
    void save_nrrd(const std::string& path, const NrrdWriteOptions& options = {}) const {
        check(tsr_grid_save_nrrd(handle_, path.c_str(), &options));
    }

    /// Saves as VTK legacy STRUCTURED_POINTS, BINARY (big endian) or ASCII.
    void save_vtk(const std::string& path, bool binary = true) const {
        check(tsr_grid_save_vtk(handle_, path.c_str(), binary ? 1u : 0u));
    }

    /// Saves the samples alone, in the grid's scalar type and `endian` (TSR_ENDIAN_*).
    void save_raw(const std::string& path, tsr_endian endian = TSR_ENDIAN_LITTLE) const {
        check(tsr_grid_save_raw(handle_, path.c_str(), endian));
    }

};

// --- Reconstruction kernels and samplers (tsr_kernel, tsr_sampler) ---------

/// Kernel weights at one fractional position α ∈ [0, 1], for the taps at
/// offsets −1, 0, 1, 2 from the cell's lower corner (see tsr_kernel_weights).
struct KernelWeights {
    std::array<double, 4> value{};  ///< ω: value weights (sum to 1).
    std::array<double, 4> first{};  ///< δ: first-derivative weights, per voxel.
    std::array<double, 4> second{}; ///< Second-derivative weights, per voxel².
};

/// A reconstruction kernel: a tsr_kernel, so it can be passed wherever the C
/// struct is expected. The default is Catmull-Rom (tsr_kernel_default()).
struct Kernel : tsr_kernel {
    /// Catmull-Rom (Keys, v = −0.5), the library default.
    Kernel() : tsr_kernel(tsr_kernel_default()) {}

    /// A copy of a C kernel (validated when it is used).
    explicit Kernel(const tsr_kernel& kernel) : tsr_kernel(kernel) {}

    /// A named kernel (TSR_PRESET_*); throws on an unknown preset.
    static Kernel preset(uint32_t which) {
        Kernel k;
        check(tsr_kernel_preset(which, &k));
        return k;
    }

    /// Keys' cubic with parameter v (−0.5: Catmull-Rom); throws unless v is finite.
    static Kernel keys(double v_param) {
        Kernel k;
        k.type = TSR_KERNEL_KEYS;
        k.v = v_param;
        k.validate();
        return k;
    }

    /// Mitchell–Netravali BC-spline; throws unless b and c are finite.
    static Kernel bc(double b_param, double c_param) {
        Kernel k;
        k.type = TSR_KERNEL_BC;
        k.b = b_param;
        k.c = c_param;
        k.validate();
        return k;
    }

    /// Catmull-Rom: Keys v = −0.5, BC (0, 0.5); what VTK's cubic mode uses.
    static Kernel catmull_rom() { return preset(TSR_PRESET_CATMULL_ROM); }
    /// The approximating cubic B-spline, BC (1, 0); C².
    static Kernel b_spline() { return preset(TSR_PRESET_B_SPLINE); }
    /// The notch filter, BC (1.5, −0.25).
    static Kernel notch() { return preset(TSR_PRESET_NOTCH); }
    /// Mitchell–Netravali's BC (1/3, 1/3).
    static Kernel mitchell() { return preset(TSR_PRESET_MITCHELL); }
    /// The interpolating cubic B-spline (prefiltered coefficients); C².
    static Kernel interpolating_bspline() { return preset(TSR_PRESET_INTERPOLATING_BSPLINE); }
    /// Linear (trilinear in 3D).
    static Kernel linear() { return preset(TSR_PRESET_LINEAR); }
    /// Nearest sample.
    static Kernel nearest() { return preset(TSR_PRESET_NEAREST); }

    /// The weights at fractional position `alpha` ∈ [0, 1]; throws for a bad
    /// kernel or alpha outside [0, 1].
    KernelWeights weights(double alpha) const {
        KernelWeights w;
        check(tsr_kernel_weights(this, alpha, w.value.data(), w.first.data(), w.second.data()));
        return w;
    }

private:
    void validate() const { (void)weights(0.0); }
};

/// Sampler query options: a tsr_sampler_options initialised from
/// tsr_sampler_options_default() (clamp outside, direct evaluation).
struct SamplerOptions : tsr_sampler_options {
    /// The library defaults.
    SamplerOptions() : tsr_sampler_options(tsr_sampler_options_default()) {}

    /// Defaults with the given outside mode (TSR_OUTSIDE_*), outside value and
    /// evaluation (TSR_EVAL_*).
    explicit SamplerOptions(tsr_outside out, float out_value = 0.0f,
                            tsr_evaluation eval = TSR_EVAL_DIRECT)
        : SamplerOptions() {
        outside = out;
        outside_value = out_value;
        evaluation = eval;
    }

    /// Clamp outside, with the given evaluation (TSR_EVAL_*).
    static SamplerOptions with_evaluation(tsr_evaluation eval) {
        return SamplerOptions(TSR_OUTSIDE_CLAMP, 0.0f, eval);
    }
};

/// A reconstruction at one point (see tsr_sampler_sample).
struct KernelSample {
    float value = 0.0f;              ///< Reconstructed value.
    std::array<float, 3> gradient{}; ///< Gradient, value per world unit.
    std::array<float, 6> hessian{};  ///< xx xy xz yy yz zz per world unit² (zero unless requested).
    bool inside = false;             ///< Whether the point is in the closed domain.
};

/// Results of Sampler::sample_batch, one entry per point.
struct KernelBatchSamples {
    std::vector<float> values;                   ///< Reconstructed values.
    std::vector<std::array<float, 3>> gradients; ///< Gradients (empty unless requested).
    std::vector<std::array<float, 6>> hessians;  ///< Hessians (empty unless requested).
    std::vector<uint8_t> inside;                 ///< 1 inside the domain, 0 outside.
    size_t n_outside = 0;                        ///< Number of points outside the domain.
};

namespace detail {
static_assert(sizeof(std::array<float, 6>) == 6 * sizeof(float), "array<float,6> must be packed");
} // namespace detail

/// A grid prepared for one kernel (tsr_sampler*). Move-only; the handle is
/// released in the destructor. It shares the grid's samples, so the Grid may
/// be destroyed first. Const methods may be called concurrently. Methods on an
/// empty (moved-from) Sampler throw Error(TSR_ERROR_NULL_ARGUMENT).
class Sampler : public detail::Handle<tsr_sampler, tsr_sampler_free> {
public:
    /// An empty sampler (no handle).
    Sampler() noexcept = default;

    /// Prepares `grid` for `kernel` (for the interpolating B-spline this
    /// computes the coefficients). Throws for a bad kernel or a grid too small
    /// for it (cubics need 4 samples on every axis that has more than 1).
    explicit Sampler(const Grid& grid, const Kernel& kernel = Kernel()) : kernel_(kernel) {
        check(tsr_sampler_create(grid.handle(), &kernel_, &handle_));
    }

    /// The kernel this sampler was created with.
    const Kernel& kernel() const noexcept { return kernel_; }

    /// Samples one world point: value, gradient, inside flag and, when
    /// `with_hessian` (C² kernels and TSR_EVAL_DIRECT only, else it throws),
    /// the Hessian.
    KernelSample sample(const std::array<double, 3>& p, const SamplerOptions& options = {},
                        bool with_hessian = false) const {
        KernelSample s;
        uint8_t inside = 0;
        check(tsr_sampler_sample(handle_, &options, p.data(), &s.value, s.gradient.data(),
                                 with_hessian ? s.hessian.data() : nullptr, &inside));
        s.inside = inside != 0;
        return s;
    }

    /// Samples many points in parallel; gradients and Hessians are filled only
    /// when requested. Bit-identical whatever the thread count.
    KernelBatchSamples sample_batch(const std::vector<std::array<double, 3>>& points,
                                    const SamplerOptions& options = {},
                                    bool with_gradients = false,
                                    bool with_hessians = false) const {
        const size_t n = points.size();
        KernelBatchSamples r;
        r.values.resize(n);
        r.inside.resize(n);
        if (with_gradients) {
            r.gradients.resize(n);
        }
        if (with_hessians) {
            r.hessians.resize(n);
        }
        r.n_outside = sample_batch(points.empty() ? nullptr : points.front().data(), n,
                                   r.values.data(),
                                   with_gradients && n > 0 ? r.gradients.front().data() : nullptr,
                                   with_hessians && n > 0 ? r.hessians.front().data() : nullptr,
                                   r.inside.data(), options);
        return r;
    }

    /// Samples `n` points (3n doubles, x y z interleaved) into caller buffers:
    /// `values` (n floats, required), `gradients` (3n floats or NULL),
    /// `hessians` (6n floats or NULL), `inside` (n bytes or NULL). Returns the
    /// number of points outside the domain. Nothing is written when it throws.
    size_t sample_batch(const double* points, size_t n, float* values,
                        float* gradients = nullptr, float* hessians = nullptr,
                        uint8_t* inside = nullptr, const SamplerOptions& options = {}) const {
        size_t n_outside = 0;
        check(tsr_sampler_sample_batch(handle_, &options, points, n, values, gradients, hessians,
                                       inside, &n_outside));
        return n_outside;
    }

private:
    Kernel kernel_;
};

/// The interpolating cubic B-spline coefficients of `grid` (pole √3 − 2,
/// mirror boundary), as a new float grid of the same geometry.
inline Grid bspline_coefficients(const Grid& grid) {
    tsr_grid* g = nullptr;
    check(tsr_grid_bspline_coefficients(grid.handle(), &g));
    return Grid(g);
}

/// Resamples `grid` with `kernel` onto the lattice dims × origin × spacing
/// (a new float grid). The outside mode of `options` must be clamp or constant.
inline Grid resample(const Grid& grid, const Kernel& kernel, const std::array<size_t, 3>& dims,
                     const std::array<double, 3>& origin, const std::array<double, 3>& spacing,
                     const SamplerOptions& options = {}) {
    tsr_grid* g = nullptr;
    check(tsr_grid_resample(grid.handle(), &kernel, dims.data(), origin.data(), spacing.data(),
                            &options, &g));
    return Grid(g);
}

// --- Curvilinear grids (tsr_curvilinear_grid) ------------------------------

/// An owned, immutable curvilinear grid (tsr_curvilinear_grid*): the i, j, k
/// topology of a regular grid with an arbitrary position and a float sample
/// at every vertex, x-fastest. Move-only; the handle is released in the
/// destructor. Const methods may be called concurrently. Methods on an empty
/// (moved-from) grid throw Error(TSR_ERROR_NULL_ARGUMENT). In the Location
/// results, `cell` is the cell (i, j, k) and `alpha` the parametric position
/// ξ ∈ [0, 1]³ in it.
class CurvilinearGrid : public detail::Handle<tsr_curvilinear_grid, tsr_curvilinear_grid_free> {
public:
    /// An empty grid (no handle).
    CurvilinearGrid() noexcept = default;

    /// Takes ownership of `handle` (may be NULL).
    explicit CurvilinearGrid(tsr_curvilinear_grid* handle) noexcept : Handle(handle) {}

    /// Copies `count` vertex positions (`points`: 3·count doubles, x y z
    /// interleaved, world units) and samples, x-fastest; `count` must equal
    /// dims[0]·dims[1]·dims[2], each dim ≥ 2. Throws TSR_ERROR_DEGENERATE for
    /// a folded, flat or inverted cell (the message names it).
    static CurvilinearGrid create(const std::array<size_t, 3>& dims, const double* points,
                                  const float* values, size_t count) {
        tsr_curvilinear_grid* g = nullptr;
        check(tsr_curvilinear_grid_create(dims.data(), points, values, count, &g));
        return CurvilinearGrid(g);
    }

    /// As create(dims, points, values, count) with vectors of equal length.
    static CurvilinearGrid create(const std::array<size_t, 3>& dims,
                                  const std::vector<std::array<double, 3>>& points,
                                  const std::vector<float>& values) {
        if (points.size() != values.size()) {
            throw Error(TSR_ERROR_INVALID_ARGUMENT,
                        "CurvilinearGrid::create: " + std::to_string(points.size()) +
                            " points but " + std::to_string(values.size()) + " values");
        }
        return create(dims, points.empty() ? nullptr : points.front().data(), values.data(),
                      values.size());
    }

    /// Vertex counts (nx, ny, nz).
    std::array<size_t, 3> dims() const {
        std::array<size_t, 3> d{};
        check(tsr_curvilinear_grid_dims(handle_, d.data()));
        return d;
    }

    /// Bounding box of the vertices: {lower, upper} corners, world units.
    std::array<std::array<double, 3>, 2> bounds() const {
        std::array<std::array<double, 3>, 2> b{};
        check(tsr_curvilinear_grid_bounds(handle_, b[0].data(), b[1].data()));
        return b;
    }

    /// Locates a world point: its cell and parametric position when inside.
    Location locate(const std::array<double, 3>& p) const {
        Location l;
        uint8_t inside = 0;
        check(tsr_curvilinear_grid_locate(handle_, p.data(), l.cell.data(), l.alpha.data(),
                                          &inside));
        l.inside = inside != 0;
        return l;
    }

    /// Locates a world point by walking from the cell `hint` (e.g. the last
    /// answer), falling back to locate() when the walk does not arrive.
    Location locate_from(const std::array<size_t, 3>& hint, const std::array<double, 3>& p) const {
        Location l;
        uint8_t inside = 0;
        check(tsr_curvilinear_grid_locate_from(handle_, hint.data(), p.data(), l.cell.data(),
                                               l.alpha.data(), &inside));
        l.inside = inside != 0;
        return l;
    }

    /// Samples one world point (value, gradient, inside flag). The options'
    /// reconstruction must be TSR_RECON_LINEAR or TSR_RECON_NEAREST.
    Sample sample(const std::array<double, 3>& p, const SampleOptions& options = {}) const {
        Sample s;
        uint8_t inside = 0;
        check(tsr_curvilinear_grid_sample(handle_, &options, p.data(), &s.value,
                                          s.gradient.data(), &inside));
        s.inside = inside != 0;
        return s;
    }

    /// Samples many points in parallel; gradients are filled only when
    /// `with_gradients` is true. Deterministic whatever the thread count.
    BatchSamples sample_batch(const std::vector<std::array<double, 3>>& points,
                              const SampleOptions& options = {},
                              bool with_gradients = false) const {
        const size_t n = points.size();
        BatchSamples r;
        r.values.resize(n);
        r.inside.resize(n);
        if (with_gradients) {
            r.gradients.resize(n);
        }
        r.n_outside = sample_batch(points.empty() ? nullptr : points.front().data(), n,
                                   r.values.data(),
                                   with_gradients && n > 0 ? r.gradients.front().data() : nullptr,
                                   r.inside.data(), options);
        return r;
    }

    /// Samples `n` points (3n doubles, x y z interleaved) into caller buffers:
    /// `values` (n floats, required), `gradients` (3n floats or NULL), `inside`
    /// (n bytes or NULL). Returns the number of points outside the grid.
    /// Nothing is written when it throws.
    size_t sample_batch(const double* points, size_t n, float* values, float* gradients = nullptr,
                        uint8_t* inside = nullptr, const SampleOptions& options = {}) const {
        size_t n_outside = 0;
        check(tsr_curvilinear_grid_sample_batch(handle_, &options, points, n, values, gradients,
                                                inside, &n_outside));
        return n_outside;
    }

};

// --- Volume filters (tsr_grid_gaussian, tsr_grid_gradient, ...) ------------

/// Filter options (tsr_filter_options) filled with the defaults: the filter's
/// own border (TSR_BORDER_DEFAULT), σ in voxels, radius factor 3.
struct FilterOptions : tsr_filter_options {
    FilterOptions() : tsr_filter_options(tsr_filter_options_default()) {}
};

namespace detail {
/// No progress callback.
struct NoProgress {};

template <class F> int call_progress(void* user, double fraction) noexcept {
    try {
        return (*static_cast<F*>(user))(fraction) ? 1 : 0;
    } catch (...) {
        return 0; // an exception cancels: it must not cross the C boundary
    }
}

/// The C callback and user pointer for a callable `bool(double)`.
template <class F> std::pair<tsr_progress_fn, void*> progress_args(F& f) noexcept {
    if constexpr (std::is_same_v<std::decay_t<F>, NoProgress>) {
        return {nullptr, nullptr};
    } else {
        return {&call_progress<std::remove_reference_t<F>>, static_cast<void*>(&f)};
    }
}
} // namespace detail

/// Gaussian smoothing e^{−d²/(2σ²)} with σ per axis (x, y, z; units per
/// `options.sigma_units`), as vtkImageGaussianSmooth. `progress` is any
/// callable `bool(double fraction)`, called from worker threads one call at a
/// time; returning false (or throwing) cancels and this throws
/// Error(TSR_ERROR_CANCELLED).
template <class F = detail::NoProgress>
Grid gaussian(const Grid& grid, const std::array<double, 3>& sigma,
              const FilterOptions& options = {}, F&& progress = {}) {
    auto [fn, user] = detail::progress_args(progress);
    tsr_grid* g = nullptr;
    check(tsr_grid_gaussian(grid.handle(), sigma.data(), &options, fn, user, &g));
    return Grid(g);
}

/// Separable convolution with one odd-length centred kernel per axis (an empty
/// vector leaves the axis as it is); border per `options` (default clamp).
template <class F = detail::NoProgress>
Grid convolve_separable(const Grid& grid, const std::vector<double>& kx,
                        const std::vector<double>& ky, const std::vector<double>& kz,
                        const FilterOptions& options = {}, F&& progress = {}) {
    auto [fn, user] = detail::progress_args(progress);
    tsr_grid* g = nullptr;
    check(tsr_grid_convolve_separable(grid.handle(), kx.empty() ? nullptr : kx.data(), kx.size(),
                                      ky.empty() ? nullptr : ky.data(), ky.size(),
                                      kz.empty() ? nullptr : kz.data(), kz.size(), &options, fn,
                                      user, &g));
    return Grid(g);
}

/// The gradient (TSR_GRADIENT_*) at every vertex, world units: 3 floats per
/// sample, x-fastest. Border per `options` (default clamp).
template <class F = detail::NoProgress>
std::vector<float> gradient(const Grid& grid, tsr_gradient_operator op,
                            const FilterOptions& options = {}, F&& progress = {}) {
    const std::array<size_t, 3> d = grid.dims();
    std::vector<float> out(3 * d[0] * d[1] * d[2]);
    auto [fn, user] = detail::progress_args(progress);
    check(tsr_grid_gradient(grid.handle(), op, &options, out.data(), out.size(), fn, user));
    return out;
}

/// The gradient magnitude |∇| as a new float grid.
template <class F = detail::NoProgress>
Grid gradient_magnitude(const Grid& grid, tsr_gradient_operator op,
                        const FilterOptions& options = {}, F&& progress = {}) {
    auto [fn, user] = detail::progress_args(progress);
    tsr_grid* g = nullptr;
    check(tsr_grid_gradient_magnitude(grid.handle(), op, &options, fn, user, &g));
    return Grid(g);
}

// --- Bilateral filter (tsr_grid_bilateral) ----------------------------------

/// Bilateral options (tsr_bilateral_options) filled with the defaults:
/// permutohedral lattice, σ_r 0.1, radius factor 3, σ in voxels.
struct BilateralOptions : tsr_bilateral_options {
    BilateralOptions() : tsr_bilateral_options(tsr_bilateral_options_default()) {}

    /// Defaults with the given method (TSR_BILATERAL_*) and range σ.
    BilateralOptions(tsr_bilateral_method m, double sigma_r) : BilateralOptions() {
        method = m;
        sigma_range = sigma_r;
    }
};

/// Bilateral filter: weights e^{−|Δx|²/(2σ²)}·e^{−Δv²/(2σ_r²)} with spatial σ
/// per axis (x, y, z; units per `options.units`) and σ_r = `options.sigma_range`,
/// by brute force or on the permutohedral lattice. `progress` as for
/// gaussian(); a new float grid of the same geometry.
template <class F = detail::NoProgress>
Grid bilateral(const Grid& grid, const std::array<double, 3>& sigma,
               const BilateralOptions& options = {}, F&& progress = {}) {
    auto [fn, user] = detail::progress_args(progress);
    tsr_grid* g = nullptr;
    check(tsr_grid_bilateral(grid.handle(), sigma.data(), &options, fn, user, &g));
    return Grid(g);
}

// --- Tetrahedral meshes (tsr_tetmesh_*) ------------------------------------

/// How grid cells are split into tets (TSR_CELL_SPLIT_FIVE or _SIX).
enum class CellSplit : tsr_cell_split { Five = TSR_CELL_SPLIT_FIVE, Six = TSR_CELL_SPLIT_SIX };

/// A point located in a mesh: the containing tet (TSR_NO_TET outside) and
/// its barycentric weights (valid only when inside).
struct TetLocation {
    uint32_t tet = TSR_NO_TET;
    std::array<double, 4> weights{};
    bool inside() const noexcept { return tet != TSR_NO_TET; }
};

/// Batch interpolation results: a value and the containing tet per point.
struct TetSamples {
    std::vector<double> values;
    std::vector<uint32_t> tets;
};

/// A tetrahedral mesh with half-face adjacency (move-only owner of a
/// tsr_tetmesh). Const member functions may be called concurrently.
class TetMesh : public detail::Handle<tsr_tetmesh, tsr_tetmesh_free> {
public:
    /// An empty mesh object (no handle).
    TetMesh() noexcept = default;

    /// Takes ownership of `handle` (may be NULL).
    explicit TetMesh(tsr_tetmesh* handle) noexcept : Handle(handle) {}

    /// Copies and validates positions and tets (0-based indices) and links
    /// the half-faces. With `fix_orientation`, negatively oriented tets are
    /// flipped (vertices 2 and 3 swapped) instead of rejected.
    static TetMesh create(const std::vector<std::array<double, 3>>& points,
                          const std::vector<std::array<uint32_t, 4>>& tets,
                          bool fix_orientation = false) {
        tsr_tetmesh_options o = tsr_tetmesh_options_default();
        o.fix_orientation = fix_orientation ? 1 : 0;
        tsr_tetmesh* m = nullptr;
        check(tsr_tetmesh_create(points.empty() ? nullptr : points.front().data(), points.size(),
                                 tets.empty() ? nullptr : tets.front().data(), tets.size(), &o,
                                 &m));
        return TetMesh(m);
    }

    /// Loads a TetGen .node/.ele pair (give either file or the basename) or
    /// a VTK legacy unstructured grid of tets (.vtk); point attributes come along.
    static TetMesh load(const std::string& path, bool fix_orientation = false) {
        tsr_tetmesh_options o = tsr_tetmesh_options_default();
        o.fix_orientation = fix_orientation ? 1 : 0;
        tsr_tetmesh* m = nullptr;
        check(tsr_tetmesh_load(path.c_str(), &o, &m));
        return TetMesh(m);
    }

    /// Splits every grid cell into 5 or 6 tets (conforming); the samples
    /// become the attribute "scalars".
    static TetMesh from_grid(const Grid& grid, CellSplit split = CellSplit::Six) {
        tsr_tetmesh* m = nullptr;
        check(tsr_tetmesh_from_grid(grid.handle(), static_cast<tsr_cell_split>(split), &m));
        return TetMesh(m);
    }

    /// As from_grid for a curvilinear grid.
    static TetMesh from_grid(const CurvilinearGrid& grid, CellSplit split = CellSplit::Six) {
        tsr_tetmesh* m = nullptr;
        check(tsr_tetmesh_from_curvilinear_grid(grid.handle(), static_cast<tsr_cell_split>(split),
                                                &m));
        return TetMesh(m);
    }

    /// Delaunay tetrahedralization of `points` (finite, |x| <= 1e307, any scale), exact
    /// and deterministic; degenerate input (cospherical, coplanar subsets)
    /// gets a valid mesh without flat tets. The mesh keeps every point in
    /// input order and its boundary is the convex hull; equal points are
    /// merged into the lowest index (see duplicates()), the others unused.
    /// Throws tessera::Error: TSR_ERROR_INVALID_ARGUMENT (a non-finite or too
    /// large coordinate, naming the point), TSR_ERROR_DEGENERATE (fewer than
    /// 4 distinct points, or all coplanar), TSR_ERROR_OUT_OF_MEMORY.
    static TetMesh delaunay(const std::vector<std::array<double, 3>>& points) {
        tsr_tetmesh* m = nullptr;
        check(tsr_delaunay(points.empty() ? nullptr : points.front().data(), points.size(), &m));
        return TetMesh(m);
    }

    /// Writes the mesh and its attributes (.vtk legacy, or TetGen .node/.ele).
    void save(const std::string& path) const { check(tsr_tetmesh_save(handle_, path.c_str())); }

    size_t num_points() const {
        size_t n = 0;
        check(tsr_tetmesh_counts(handle_, &n, nullptr, nullptr));
        return n;
    }
    size_t num_tets() const {
        size_t n = 0;
        check(tsr_tetmesh_counts(handle_, nullptr, &n, nullptr));
        return n;
    }
    /// How many input tets were flipped by fix_orientation.
    size_t num_flipped() const {
        size_t n = 0;
        check(tsr_tetmesh_counts(handle_, nullptr, nullptr, &n));
        return n;
    }

    /// Vertex positions (3 doubles each), owned by the mesh.
    const std::array<double, 3>* points() const {
        const double* p = nullptr;
        check(tsr_tetmesh_arrays(handle_, &p, nullptr, nullptr));
        return reinterpret_cast<const std::array<double, 3>*>(p);
    }
    /// Tets (4 vertex indices, positively oriented), owned by the mesh.
    const std::array<uint32_t, 4>* tets() const {
        const uint32_t* t = nullptr;
        check(tsr_tetmesh_arrays(handle_, nullptr, &t, nullptr));
        return reinterpret_cast<const std::array<uint32_t, 4>*>(t);
    }
    /// opposite[4t + f]: the neighbour's half-face or TSR_BOUNDARY (4·num_tets entries).
    const uint32_t* opposite() const {
        const uint32_t* o = nullptr;
        check(tsr_tetmesh_arrays(handle_, nullptr, nullptr, &o));
        return o;
    }

    /// Adds a per-vertex attribute (one finite value per vertex); returns its index.
    uint32_t add_attribute(const std::string& name, const std::vector<double>& values) {
        uint32_t index = 0;
        check(tsr_tetmesh_add_attribute(handle_, name.c_str(), values.data(), values.size(),
                                        &index));
        return index;
    }
    /// Index of the attribute called `name` (throws if there is none).
    uint32_t attribute_index(const std::string& name) const {
        uint32_t index = 0;
        check(tsr_tetmesh_attribute_index(handle_, name.c_str(), &index));
        return index;
    }
    uint32_t num_attributes() const {
        uint32_t n = 0;
        check(tsr_tetmesh_num_attributes(handle_, &n));
        return n;
    }
    std::string attribute_name(uint32_t index) const {
        const char* name = nullptr;
        check(tsr_tetmesh_attribute(handle_, index, &name, nullptr));
        return name;
    }
    /// The attribute's num_points() values, owned by the mesh.
    const double* attribute(uint32_t index) const {
        const double* v = nullptr;
        check(tsr_tetmesh_attribute(handle_, index, nullptr, &v));
        return v;
    }

    /// Boundary half-faces (4t + f), ascending.
    std::vector<uint32_t> boundary_faces() const {
        size_t n = 0;
        check(tsr_tetmesh_boundary_faces(handle_, nullptr, 0, &n));
        std::vector<uint32_t> f(n);
        check(tsr_tetmesh_boundary_faces(handle_, f.data(), f.size(), &n));
        return f;
    }
    /// Boundary triangles (mesh vertex indices), counter-clockwise from outside.
    std::vector<std::array<uint32_t, 3>> boundary_triangles() const {
        size_t n = 0;
        check(tsr_tetmesh_boundary_triangles(handle_, nullptr, 0, &n));
        std::vector<std::array<uint32_t, 3>> t(n);
        check(tsr_tetmesh_boundary_triangles(handle_, n ? t.front().data() : nullptr, n, &n));
        return t;
    }

    /// Locates one point, walking from `hint` (a nearby tet) when given.
    TetLocation locate(const std::array<double, 3>& p, uint32_t hint = TSR_NO_TET) const {
        TetLocation l;
        check(tsr_tetmesh_locate_point(handle_, p.data(), hint, &l.tet, l.weights.data()));
        return l;
    }
    /// Locates many points in parallel; TSR_NO_TET for points outside.
    std::vector<uint32_t> locate(const std::vector<std::array<double, 3>>& points) const {
        std::vector<uint32_t> t(points.size());
        check(tsr_tetmesh_locate(handle_, points.empty() ? nullptr : points.front().data(),
                                 points.size(), t.data()));
        return t;
    }
    /// Interpolates attribute `attribute` barycentrically at many points
    /// (`outside` where no tet contains the point).
    TetSamples interpolate(uint32_t attribute, const std::vector<std::array<double, 3>>& points,
                           double outside = 0.0) const {
        TetSamples s;
        s.values.resize(points.size());
        s.tets.resize(points.size());
        check(tsr_tetmesh_interpolate(handle_, attribute,
                                      points.empty() ? nullptr : points.front().data(),
                                      points.size(), outside, s.tets.data(), s.values.data()));
        return s;
    }
    /// Constant per-tet gradients (per_vertex false) or volume-weighted
    /// per-vertex gradients (true) of attribute `attribute`.
    std::vector<std::array<double, 3>> gradients(uint32_t attribute, bool per_vertex) const {
        std::vector<std::array<double, 3>> g(per_vertex ? num_points() : num_tets());
        check(tsr_tetmesh_gradients(handle_, attribute, per_vertex ? 1 : 0, g.front().data()));
        return g;
    }
    /// Continuous gradients at points (interpolated vertex gradients).
    std::vector<std::array<double, 3>>
    interpolate_gradient(uint32_t attribute, const std::vector<std::array<double, 3>>& points,
                         double outside = 0.0) const {
        std::vector<std::array<double, 3>> g(points.size());
        check(tsr_tetmesh_interpolate_gradient(
            handle_, attribute, points.empty() ? nullptr : points.front().data(), points.size(),
            outside, nullptr, points.empty() ? nullptr : g.front().data()));
        return g;
    }

    /// The points delaunay() merged, as (duplicate, kept) sorted by duplicate;
    /// `kept` is the lowest index of equal points, the one the tets use.
    /// Empty for meshes not made by delaunay().
    std::vector<std::array<uint32_t, 2>> duplicates() const {
        const uint32_t* p = nullptr;
        size_t n = 0;
        check(tsr_tetmesh_duplicates(handle_, &p, &n));
        std::vector<std::array<uint32_t, 2>> d(n);
        for (size_t i = 0; i < n; i++) {
            d[i] = {p[2 * i], p[2 * i + 1]};
        }
        return d;
    }

    /// Quality of every tet (volume, radius ratio, radius–edge ratio, dihedral angles).
    std::vector<tsr_tet_quality> quality() const {
        std::vector<tsr_tet_quality> q(num_tets());
        check(tsr_tetmesh_quality(handle_, q.data()));
        return q;
    }
    /// Minimum, maximum and mean of each quality measure.
    tsr_tet_quality_stats quality_stats() const {
        tsr_tet_quality_stats s{};
        check(tsr_tetmesh_quality_stats(handle_, &s));
        return s;
    }

    explicit operator bool() const noexcept { return handle_ != nullptr; }

};

// --- Surface meshes (tsr_surface_*) -----------------------------------------

/// Topology of a surface (tsr_topology): counts over the faces' edges and
/// the vertices faces use, and the derived flags.
struct SurfaceTopology {
    size_t vertices = 0, edges = 0, faces = 0;
    size_t boundary_edges = 0, non_manifold_edges = 0, inconsistent_edges = 0;
    int64_t euler_characteristic = 0;
    bool edge_manifold = false, closed = false, oriented = false;
};

/// Axis-aligned bounds of a surface's vertices.
struct Bounds {
    std::array<double, 3> min{}, max{};
};

/// A polygon surface mesh (move-only owner of a tsr_surface): positions,
/// faces of 3 or more vertices counter-clockwise from outside (face i is
/// indices()[offsets()[i] .. offsets()[i+1]]), optional per-vertex normals
/// and named per-vertex attributes. Const member functions may be called
/// concurrently. Every failure throws tessera::Error.
class Surface : public detail::Handle<tsr_surface, tsr_surface_free> {
public:
    /// An empty object (no handle).
    Surface() noexcept = default;

    /// Takes ownership of `handle` (may be NULL).
    explicit Surface(tsr_surface* handle) noexcept : Handle(handle) {}

    /// Copies and validates positions and polygons given one vector of
    /// 0-based vertex indices per face (each at least 3, no repeats).
    static Surface create(const std::vector<std::array<double, 3>>& positions,
                          const std::vector<std::vector<uint32_t>>& faces) {
        std::vector<size_t> offsets{0};
        std::vector<uint32_t> indices;
        for (const auto& f : faces) {
            indices.insert(indices.end(), f.begin(), f.end());
            offsets.push_back(indices.size());
        }
        return create(positions, offsets, indices);
    }

    /// Copies and validates the compact layout: offsets (num_faces + 1,
    /// from 0 to indices.size()) into the flat index array.
    static Surface create(const std::vector<std::array<double, 3>>& positions,
                          const std::vector<size_t>& offsets,
                          const std::vector<uint32_t>& indices) {
        tsr_surface* m = nullptr;
        check(tsr_surface_create(positions.empty() ? nullptr : positions.front().data(),
                                 positions.size(), offsets.empty() ? nullptr : offsets.data(),
                                 indices.empty() ? nullptr : indices.data(),
                                 offsets.empty() ? 0 : offsets.size() - 1, &m));
        return Surface(m);
    }

    /// Copies and validates a triangle mesh.
    static Surface create_triangles(const std::vector<std::array<double, 3>>& positions,
                                    const std::vector<std::array<uint32_t, 3>>& triangles) {
        tsr_surface* m = nullptr;
        check(tsr_surface_create_triangles(
            positions.empty() ? nullptr : positions.front().data(), positions.size(),
            triangles.empty() ? nullptr : triangles.front().data(), triangles.size(), &m));
        return Surface(m);
    }

    /// Loads .obj, .ply (ASCII, binary little or big endian), .off, .vtk
    /// (legacy POLYDATA, ASCII or BINARY) or .stl, by extension.
    static Surface load(const std::string& path) {
        tsr_surface* m = nullptr;
        check(tsr_surface_load(path.c_str(), &m));
        return Surface(m);
    }

    /// Writes by extension: .ply (binary little endian, doubles), .obj,
    /// .off, .vtk (legacy 4.2 ASCII) or .stl (binary, float positions).
    void save(const std::string& path) const { check(tsr_surface_save(handle_, path.c_str())); }

    size_t num_vertices() const {
        size_t n = 0;
        check(tsr_surface_counts(handle_, &n, nullptr, nullptr));
        return n;
    }
    size_t num_faces() const {
        size_t n = 0;
        check(tsr_surface_counts(handle_, nullptr, &n, nullptr));
        return n;
    }
    /// The length of the flat index array (offsets()[num_faces()]).
    size_t num_indices() const {
        size_t n = 0;
        check(tsr_surface_counts(handle_, nullptr, nullptr, &n));
        return n;
    }

    /// Vertex positions (num_vertices()), owned by the mesh.
    const std::array<double, 3>* positions() const {
        const double* p = nullptr;
        check(tsr_surface_arrays(handle_, &p, nullptr, nullptr, nullptr));
        return reinterpret_cast<const std::array<double, 3>*>(p);
    }
    /// Face offsets (num_faces() + 1), owned by the mesh.
    const size_t* offsets() const {
        const size_t* o = nullptr;
        check(tsr_surface_arrays(handle_, nullptr, &o, nullptr, nullptr));
        return o;
    }
    /// The flat vertex index array (num_indices()), owned by the mesh.
    const uint32_t* indices() const {
        const uint32_t* i = nullptr;
        check(tsr_surface_arrays(handle_, nullptr, nullptr, &i, nullptr));
        return i;
    }
    /// Per-vertex normals (num_vertices()), owned by the mesh; NULL if none.
    const std::array<double, 3>* normals() const {
        const double* n = nullptr;
        check(tsr_surface_arrays(handle_, nullptr, nullptr, nullptr, &n));
        return reinterpret_cast<const std::array<double, 3>*>(n);
    }
    /// The vertices of face `i` (copied); throws std::out_of_range when
    /// `i >= num_faces()`.
    std::vector<uint32_t> face(size_t i) const {
        const size_t* o = offsets();
        const uint32_t* idx = indices();
        if (i >= num_faces()) {
            throw std::out_of_range("tessera::Surface::face: index out of range");
        }
        return std::vector<uint32_t>(idx + o[i], idx + o[i + 1]);
    }
    /// Every face as a vector of vertex indices (copied).
    std::vector<std::vector<uint32_t>> faces() const {
        const size_t* o = offsets();
        const uint32_t* idx = indices();
        const size_t n = num_faces();
        std::vector<std::vector<uint32_t>> f(n);
        for (size_t i = 0; i < n; i++) {
            f[i].assign(idx + o[i], idx + o[i + 1]);
        }
        return f;
    }

    /// Sets per-vertex normals (one finite vector per vertex); an empty
    /// vector removes them.
    void set_normals(const std::vector<std::array<double, 3>>& normals) {
        check(tsr_surface_set_normals(handle_, normals.empty() ? nullptr : normals.front().data(),
                                      normals.size()));
    }

    /// Adds a per-vertex attribute under a new name; returns its index.
    uint32_t add_attribute(const std::string& name, const std::vector<double>& values) {
        uint32_t index = 0;
        check(tsr_surface_add_attribute(handle_, name.c_str(),
                                        values.empty() ? nullptr : values.data(), values.size(),
                                        &index));
        return index;
    }
    /// Index of the attribute called `name` (throws if there is none).
    uint32_t attribute_index(const std::string& name) const {
        uint32_t index = 0;
        check(tsr_surface_attribute_index(handle_, name.c_str(), &index));
        return index;
    }
    uint32_t num_attributes() const {
        uint32_t n = 0;
        check(tsr_surface_num_attributes(handle_, &n));
        return n;
    }
    std::string attribute_name(uint32_t index) const {
        const char* name = nullptr;
        check(tsr_surface_attribute(handle_, index, &name, nullptr));
        return name;
    }
    /// The attribute's num_vertices() values, owned by the mesh.
    const double* attribute(uint32_t index) const {
        const double* v = nullptr;
        check(tsr_surface_attribute(handle_, index, nullptr, &v));
        return v;
    }

    /// Edge-table topology: counts, Euler characteristic, manifold/closed/oriented.
    SurfaceTopology topology() const {
        tsr_topology t{};
        check(tsr_surface_topology(handle_, &t));
        SurfaceTopology r;
        r.vertices = t.vertices;
        r.edges = t.edges;
        r.faces = t.faces;
        r.boundary_edges = t.boundary_edges;
        r.non_manifold_edges = t.non_manifold_edges;
        r.inconsistent_edges = t.inconsistent_edges;
        r.euler_characteristic = t.euler_characteristic;
        r.edge_manifold = t.edge_manifold != 0;
        r.closed = t.closed != 0;
        r.oriented = t.oriented != 0;
        return r;
    }
    /// Area of the fan triangulation of the faces (square world units).
    double area() const {
        double a = 0.0;
        check(tsr_surface_area(handle_, &a));
        return a;
    }
    /// Signed enclosed volume (cubic world units; positive for a closed,
    /// outward-oriented surface).
    double volume() const {
        double v = 0.0;
        check(tsr_surface_volume(handle_, &v));
        return v;
    }
    /// Bounds of all vertices (throws TSR_ERROR_DEGENERATE when there are none).
    Bounds bounds() const {
        double b[6] = {0, 0, 0, 0, 0, 0};
        check(tsr_surface_bounds(handle_, b));
        Bounds r;
        r.min = {b[0], b[1], b[2]};
        r.max = {b[3], b[4], b[5]};
        return r;
    }
    /// A new mesh with every face fan-triangulated (normals, attributes kept).
    Surface triangulated() const {
        tsr_surface* m = nullptr;
        check(tsr_surface_triangulate(handle_, &m));
        return Surface(m);
    }

    explicit operator bool() const noexcept { return handle_ != nullptr; }

};

// --- Isosurfaces (tsr_isosurface*) -----------------------------------------

/// Options for isosurface(): normals on by default.
struct IsosurfaceOptions : tsr_isosurface_options {
    IsosurfaceOptions() : tsr_isosurface_options(tsr_isosurface_options_default()) {}
    IsosurfaceOptions& with_normals(bool on) {
        normals = on ? 1 : 0;
        return *this;
    }
    /// TSR_AMBIGUOUS_DECIDER (default), TSR_AMBIGUOUS_JOIN_ABOVE,
    /// TSR_AMBIGUOUS_SEPARATE_ABOVE (VTK's connectivity) or
    /// TSR_AMBIGUOUS_VTK (VTK's triangles, samples >= iso inside).
    IsosurfaceOptions& with_ambiguous_faces(uint32_t rule) {
        ambiguous_faces = rule;
        return *this;
    }
};

/// The marching-cubes isosurface at `iso` of a grid: closed, edge-manifold
/// and consistently oriented wherever the level set stays inside the grid;
/// samples > iso are inside, triangles face out of that region. Empty when
/// iso is outside the range.
inline Surface isosurface(const Grid& grid, double iso,
                          const IsosurfaceOptions& options = IsosurfaceOptions()) {
    tsr_surface* s = nullptr;
    check(tsr_isosurface(grid.handle(), iso, &options, &s));
    return Surface(s);
}

/// The marching-tetrahedra isosurface at `iso` of vertex attribute
/// `attribute` of a tet mesh (linear per tet; normals and every attribute
/// carried to the vertices).
inline Surface isosurface(const TetMesh& mesh, uint32_t attribute, double iso) {
    tsr_surface* s = nullptr;
    check(tsr_tetmesh_isosurface(mesh.handle(), attribute, iso, &s));
    return Surface(s);
}

/// A float field carried to the isosurface's vertices (as many samples as
/// the volume, x fastest).
struct IsosurfaceField {
    std::string name;
    const float* values;
};

/// The isosurface of raw float samples (x fastest; NaN or inf mark missing
/// samples, whose cells are skipped), carrying `fields` to per-vertex
/// attributes.
inline Surface isosurface(const std::array<size_t, 3>& dims, const std::array<double, 3>& origin,
                          const std::array<double, 3>& spacing, const float* values, double iso,
                          const std::vector<IsosurfaceField>& fields = {},
                          const IsosurfaceOptions& options = IsosurfaceOptions()) {
    std::vector<const float*> arrays;
    std::vector<const char*> names;
    for (const auto& f : fields) {
        arrays.push_back(f.values);
        names.push_back(f.name.c_str());
    }
    tsr_surface* s = nullptr;
    check(tsr_isosurface_samples(dims.data(), origin.data(), spacing.data(), values, iso,
                                 fields.size(), arrays.empty() ? nullptr : arrays.data(),
                                 names.empty() ? nullptr : names.data(), &options, &s));
    return Surface(s);
}

// --- Slice contours (tsr_polygon_stack) --------------------------------------

/// One contour of a slice: (u, v) points in world units, counter-clockwise
/// around the region above the iso-value (holes clockwise); `closed` when
/// the last point connects back to the first.
struct Contour {
    bool closed = false;
    std::vector<std::array<double, 2>> points;
};

/// Contours on parallel slices normal to one axis (move-only owner of a
/// tsr_polygon_stack). Points are (u, v) in the right-handed in-plane frame:
/// axis z → (x, y), x → (y, z), y → (z, x). Const member functions may be
/// called concurrently.
class PolygonStack : public detail::Handle<tsr_polygon_stack, tsr_polygon_stack_free> {
public:
    /// An empty stack object (no handle).
    PolygonStack() noexcept = default;

    /// Takes ownership of `handle` (may be NULL).
    explicit PolygonStack(tsr_polygon_stack* handle) noexcept : Handle(handle) {}

    /// A stack copied from arrays (tsr_polygon_stack_create): slice `s` at
    /// `positions[s]` holds contours `slice_offsets[s]` to
    /// `slice_offsets[s + 1]`, contour `c` the points `point_offsets[c]` to
    /// `point_offsets[c + 1]` of `points` (u v interleaved); all closed when
    /// `closed` is empty, else contour `c` is closed when `closed[c]` != 0.
    static PolygonStack create(uint32_t axis, const std::vector<double>& positions,
                               const std::vector<size_t>& slice_offsets,
                               const std::vector<size_t>& point_offsets, const std::vector<double>& points,
                               const std::vector<uint32_t>& closed = {}) {
        if (slice_offsets.size() != positions.size() + 1 || slice_offsets.back() + 1 != point_offsets.size() ||
            points.size() != 2 * point_offsets.back() ||
            (!closed.empty() && closed.size() + 1 != point_offsets.size()))
            throw Error(TSR_ERROR_INVALID_ARGUMENT,
                        "PolygonStack::create: array sizes do not match (n_slices + 1 slice offsets, "
                        "n_contours + 1 point offsets, 2 doubles per point, a flag per contour)");
        tsr_polygon_stack* s = nullptr;
        check(tsr_polygon_stack_create(axis, positions.size(), positions.data(), slice_offsets.data(),
                                       point_offsets.data(), closed.empty() ? nullptr : closed.data(),
                                       points.data(), &s));
        return PolygonStack(s);
    }

    /// The closed planar contours of ROI `roi` of a DICOM RT structure set
    /// (tsr_polygon_stack_from_rtstruct); tile it with
    /// TSR_TILE_ORIENTATION_FROM_NESTING.
    static PolygonStack from_rtstruct(const std::string& path, const std::string& roi) {
        tsr_polygon_stack* s = nullptr;
        check(tsr_polygon_stack_from_rtstruct(path.c_str(), roi.c_str(), &s));
        return PolygonStack(s);
    }

    /// Marching squares on grid slice `index` normal to `axis` (0, 1, 2 =
    /// x, y, z) at `iso`: a stack of one slice (see tsr_slice_contours).
    static PolygonStack slice(const Grid& grid, uint32_t axis, size_t index, double iso) {
        tsr_polygon_stack* s = nullptr;
        check(tsr_slice_contours(grid.handle(), axis, index, iso, &s));
        return PolygonStack(s);
    }

    /// Every slice of `grid` normal to `axis` at `iso` (see tsr_grid_slices).
    static PolygonStack slices(const Grid& grid, uint32_t axis, double iso) {
        tsr_polygon_stack* s = nullptr;
        check(tsr_grid_slices(grid.handle(), axis, iso, &s));
        return PolygonStack(s);
    }

    /// The contours of label `label` of a label volume on every `every`-th
    /// slice normal to `axis`, closed at the volume border
    /// (tsr_polygon_stack_from_label).
    static PolygonStack from_label(const Grid& grid, double label, uint32_t axis, size_t every = 1) {
        tsr_polygon_stack* s = nullptr;
        check(tsr_polygon_stack_from_label(grid.handle(), label, axis, every, &s));
        return PolygonStack(s);
    }

    /// Reads the `tessera-polygon-stack 1` text format.
    static PolygonStack load(const std::string& path) {
        tsr_polygon_stack* s = nullptr;
        check(tsr_polygon_stack_load(path.c_str(), &s));
        return PolygonStack(s);
    }

    /// Writes the `tessera-polygon-stack 1` text format (exact round trip).
    void save(const std::string& path) const {
        check(tsr_polygon_stack_save(handle_, path.c_str()));
    }

    /// The axis the slices are normal to (0, 1, 2 = x, y, z).
    uint32_t axis() const {
        uint32_t a = 0;
        check(tsr_polygon_stack_axis(handle_, &a));
        return a;
    }

    /// The number of slices.
    size_t num_slices() const {
        size_t n = 0;
        check(tsr_polygon_stack_counts(handle_, &n, nullptr, nullptr, nullptr));
        return n;
    }

    /// Totals: closed contours, open contours, points.
    std::array<size_t, 3> counts() const {
        std::array<size_t, 3> c{};
        check(tsr_polygon_stack_counts(handle_, nullptr, &c[0], &c[1], &c[2]));
        return c;
    }

    /// Position of slice `slice` along the axis, world units.
    double position(size_t slice) const {
        double p = 0.0;
        check(tsr_polygon_stack_slice(handle_, slice, &p, nullptr));
        return p;
    }

    /// The number of contours of slice `slice`.
    size_t num_contours(size_t slice) const {
        size_t n = 0;
        check(tsr_polygon_stack_slice(handle_, slice, nullptr, &n));
        return n;
    }

    /// A copy of contour `contour` of slice `slice`.
    Contour contour(size_t slice, size_t contour) const {
        uint32_t closed = 0;
        size_t n = 0;
        const double* p = nullptr;
        check(tsr_polygon_stack_contour(handle_, slice, contour, &closed, &n, &p));
        Contour c;
        c.closed = closed != 0;
        c.points.resize(n);
        for (size_t i = 0; i < n; i++) {
            c.points[i] = {p[2 * i], p[2 * i + 1]};
        }
        return c;
    }

    /// Copies of every contour of slice `slice`.
    std::vector<Contour> contours(size_t slice) const {
        std::vector<Contour> out(num_contours(slice));
        for (size_t i = 0; i < out.size(); i++) {
            out[i] = contour(slice, i);
        }
        return out;
    }

    explicit operator bool() const noexcept { return handle_ != nullptr; }

};


// --- Contour tiling (tsr_tile) ---------------------------------------------------

/// Tiling options (tsr_tile_options); passes wherever the C struct is expected.
struct TileOptions : tsr_tile_options {
    TileOptions() : tsr_tile_options(tsr_tile_options_default()) {}
};

/// The closed, outward-oriented triangle surface through the contours of
/// `stack`, branching where contours have several partners and roofed where
/// they have none (tsr_tile).
inline Surface tile(const PolygonStack& stack, const TileOptions& options = TileOptions()) {
    tsr_surface* s = nullptr;
    check(tsr_tile(stack.handle(), &options, &s));
    return Surface(s);
}

/// What tsr_tile_check finds of `surface` as a tiling of `stack`: closed,
/// manifold, oriented, free of self-intersections, consistent with the
/// slice planes (`passed` when all hold and the volume is positive).
inline tsr_tile_checks check_tiling(const Surface& surface, const PolygonStack& stack,
                                    uint32_t orientation = TSR_TILE_ORIENTATION_CHECKED) {
    tsr_tile_checks c{};
    check(tsr_tile_check(surface.handle(), stack.handle(), orientation, &c));
    return c;
}

/// The tets of the solid that `surface` (tile(stack, options)'s output)
/// bounds, slab by slab: its vertices first, then any Steiner points; its
/// boundary is the surface (tsr_tile_tets).
inline TetMesh tile_tets(const PolygonStack& stack, const Surface& surface,
                         const TileOptions& options = TileOptions()) {
    tsr_tetmesh* m = nullptr;
    check(tsr_tile_tets(stack.handle(), surface.handle(), &options, &m));
    return TetMesh(m);
}

/// What tsr_tile_tet_check finds of `mesh` as a tetrahedralization of
/// `surface`: inverted tets, boundary = surface, volumes, Steiner points.
inline tsr_tile_tet_checks check_tile_tets(const Surface& surface, const TetMesh& mesh) {
    tsr_tile_tet_checks c{};
    check(tsr_tile_tet_check(surface.handle(), mesh.handle(), &c));
    return c;
}


// --- Subdivision surfaces (tsr_subdivide_catmark, tsr_subdivide_loop, tsr_subdiv_*)

/// Catmull–Clark and Loop options (tsr_subdiv_options); the defaults are OpenSubdiv's
/// regression defaults. Passes wherever the C struct is expected.
struct SubdivOptions : tsr_subdiv_options {
    SubdivOptions() : tsr_subdiv_options(tsr_subdiv_options_default()) {}
    /// TSR_BOUNDARY_EDGE_ONLY (default), TSR_BOUNDARY_EDGE_AND_CORNER or TSR_BOUNDARY_NONE.
    SubdivOptions& with_boundary(uint32_t rule) {
        boundary = rule;
        return *this;
    }
    /// TSR_TRIANGLES_CATMARK (default) or TSR_TRIANGLES_SMOOTH.
    SubdivOptions& with_triangles(uint32_t rule) {
        triangles = rule;
        return *this;
    }
    /// TSR_CREASING_UNIFORM (default) or TSR_CREASING_CHAIKIN.
    SubdivOptions& with_creasing(uint32_t method) {
        creasing = method;
        return *this;
    }
    /// Loop only: TSR_LOOP_WEIGHTS_LOOP (default) or TSR_LOOP_WEIGHTS_WARREN.
    SubdivOptions& with_loop_weights(uint32_t weights) {
        loop_weights = weights;
        return *this;
    }
};

/// Sharpness tags of a base mesh, owning their arrays: creases on edges
/// (vertex pairs), corners (vertex sharpness) and hole faces, all 0-based.
/// Sharpness is ≥ 0; TSR_SHARPNESS_INFINITE and above is infinitely sharp.
struct SubdivTags {
    std::vector<uint32_t> crease_vertices; ///< 2 per crease
    std::vector<float> crease_sharpness;
    std::vector<uint32_t> corner_vertices;
    std::vector<float> corner_sharpness;
    std::vector<uint32_t> holes;

    SubdivTags& crease(uint32_t a, uint32_t b, float sharpness) {
        crease_vertices.push_back(a);
        crease_vertices.push_back(b);
        crease_sharpness.push_back(sharpness);
        return *this;
    }
    SubdivTags& corner(uint32_t v, float sharpness) {
        corner_vertices.push_back(v);
        corner_sharpness.push_back(sharpness);
        return *this;
    }
    SubdivTags& hole(uint32_t face) {
        holes.push_back(face);
        return *this;
    }

    /// A C view of the arrays, valid while this object is unchanged. Throws
    /// tessera::Error (TSR_ERROR_INVALID_ARGUMENT) when the arrays disagree
    /// in length.
    tsr_subdiv_tags view() const {
        if (crease_vertices.size() != 2 * crease_sharpness.size() ||
            corner_vertices.size() != corner_sharpness.size()) {
            throw Error(TSR_ERROR_INVALID_ARGUMENT,
                        "SubdivTags: 2 crease vertices per crease sharpness and one corner "
                        "sharpness per corner vertex are needed");
        }
        tsr_subdiv_tags t{};
        t.n_creases = crease_sharpness.size();
        t.crease_vertices = crease_vertices.empty() ? nullptr : crease_vertices.data();
        t.crease_sharpness = crease_sharpness.empty() ? nullptr : crease_sharpness.data();
        t.n_corners = corner_sharpness.size();
        t.corner_vertices = corner_vertices.empty() ? nullptr : corner_vertices.data();
        t.corner_sharpness = corner_sharpness.empty() ? nullptr : corner_sharpness.data();
        t.n_holes = holes.size();
        t.holes = holes.empty() ? nullptr : holes.data();
        return t;
    }
};

/// A Catmull–Clark refinement of a base mesh's topology (move-only owner
/// of a tsr_subdiv_refiner): every level's topology and sharpness, so that
/// any number of per-vertex attributes are interpolated cheaply. Const
/// member functions may be called concurrently.
class SubdivRefiner : public detail::Handle<tsr_subdiv_refiner, tsr_subdiv_refiner_free> {
public:
    SubdivRefiner() noexcept = default;
    /// Takes ownership of `handle` (may be NULL); `levels` is its refinement depth.
    SubdivRefiner(tsr_subdiv_refiner* handle, uint32_t levels) noexcept
        : Handle(handle), levels_(levels) {}

    /// Refines the faces of `base` (its positions are not used) `levels`
    /// times with OpenSubdiv's Catmark rules.
    static SubdivRefiner catmark(const Surface& base, uint32_t levels,
                                 const SubdivTags& tags = SubdivTags(),
                                 const SubdivOptions& options = SubdivOptions()) {
        const tsr_subdiv_tags t = tags.view();
        tsr_subdiv_refiner* r = nullptr;
        check(tsr_subdiv_refine_catmark(base.num_vertices(), base.offsets(), base.num_faces(),
                                        base.indices(), &t, &options, levels, &r));
        return SubdivRefiner(r, levels);
    }
    /// Refines the topology of the triangle mesh `base` `levels` times with
    /// OpenSubdiv's Loop rules (options.triangles is ignored).
    static SubdivRefiner loop(const Surface& base, uint32_t levels,
                              const SubdivTags& tags = SubdivTags(),
                              const SubdivOptions& options = SubdivOptions()) {
        const tsr_subdiv_tags t = tags.view();
        tsr_subdiv_refiner* r = nullptr;
        check(tsr_subdiv_refine_loop(base.num_vertices(), base.offsets(), base.num_faces(),
                                     base.indices(), &t, &options, levels, &r));
        return SubdivRefiner(r, levels);
    }

    /// The number of refinements (the last level's index).
    uint32_t max_level() const noexcept { return levels_; }

    /// Vertices of level `level` (0: the base mesh).
    size_t num_vertices(uint32_t level) const {
        size_t n = 0;
        check(tsr_subdiv_level_counts(handle_, level, &n, nullptr));
        return n;
    }
    /// Faces of level `level`, hole faces included.
    size_t num_faces(uint32_t level) const {
        size_t n = 0;
        check(tsr_subdiv_level_counts(handle_, level, nullptr, &n));
        return n;
    }

    /// A per-vertex attribute of `components` doubles per base vertex,
    /// interpolated to the last level (num_vertices(max_level()) ·
    /// components values).
    std::vector<double> interpolate(const std::vector<double>& base, size_t components) const {
        if (components == 0 || base.size() != components * num_vertices(0)) {
            throw Error(TSR_ERROR_INVALID_ARGUMENT,
                        "SubdivRefiner::interpolate: base needs components (> 0) values per base vertex");
        }
        std::vector<double> out(num_vertices(levels_) * components);
        check(tsr_subdiv_interpolate(handle_, base.data(), components, out.data()));
        return out;
    }

    explicit operator bool() const noexcept { return handle_ != nullptr; }

private:
    uint32_t levels_ = 0;
};

/// Catmull–Clark subdivision of `base`, `levels` times (OpenSubdiv's Catmark
/// rules and vertex numbering; faces of holes left out).
inline Surface subdivide_catmark(const Surface& base, uint32_t levels,
                                 const SubdivTags& tags = SubdivTags(),
                                 const SubdivOptions& options = SubdivOptions()) {
    const tsr_subdiv_tags t = tags.view();
    tsr_surface* s = nullptr;
    const double* p = base.num_vertices() == 0 ? nullptr : base.positions()->data();
    check(tsr_subdivide_catmark(p, base.num_vertices(), base.offsets(),
                                base.num_faces(), base.indices(), &t, &options, levels, &s));
    return Surface(s);
}

/// Loop subdivision of the triangle mesh `base`, `levels` times (OpenSubdiv's
/// Loop rules and vertex numbering; faces of holes left out).
inline Surface subdivide_loop(const Surface& base, uint32_t levels,
                              const SubdivTags& tags = SubdivTags(),
                              const SubdivOptions& options = SubdivOptions()) {
    const tsr_subdiv_tags t = tags.view();
    tsr_surface* s = nullptr;
    const double* p = base.num_vertices() == 0 ? nullptr : base.positions()->data();
    check(tsr_subdivide_loop(p, base.num_vertices(), base.offsets(), base.num_faces(),
                             base.indices(), &t, &options, levels, &s));
    return Surface(s);
}

/// The sharp features of `mesh` at a dihedral-angle threshold in degrees
/// (tsr_subdiv_tag_features), as infinitely sharp tags.
inline SubdivTags tag_features(const Surface& mesh, double angle_degrees) {
    const double* p = mesh.num_vertices() == 0 ? nullptr : mesh.positions()->data();
    size_t n_creases = 0, n_corners = 0;
    check(tsr_subdiv_tag_features(p, mesh.num_vertices(), mesh.offsets(), mesh.num_faces(),
                                  mesh.indices(), angle_degrees, nullptr, 0, &n_creases, nullptr,
                                  0, &n_corners));
    SubdivTags tags;
    tags.crease_vertices.resize(2 * n_creases);
    tags.corner_vertices.resize(n_corners);
    // One spare slot keeps the arrays non-NULL when a count is 0.
    tags.crease_vertices.reserve(2 * n_creases + 2);
    tags.corner_vertices.reserve(n_corners + 1);
    check(tsr_subdiv_tag_features(p, mesh.num_vertices(), mesh.offsets(), mesh.num_faces(),
                                  mesh.indices(), angle_degrees, tags.crease_vertices.data(),
                                  n_creases, &n_creases, tags.corner_vertices.data(), n_corners,
                                  &n_corners));
    tags.crease_sharpness.assign(n_creases, TSR_SHARPNESS_INFINITE);
    tags.corner_sharpness.assign(n_corners, TSR_SHARPNESS_INFINITE);
    return tags;
}

// --- Curve subdivision and the butterfly scheme (tsr_subdivide_curve,
// tsr_curve_bspline_limit, tsr_subdivide_butterfly) -------------------------

/// A curve subdivision scheme (docs/curves.md).
enum class CurveScheme : uint32_t {
    /// Uniform cubic B-spline; open ends stay fixed.
    bspline = TSR_CURVE_BSPLINE,
    /// Interpolating 4-point scheme (Dyn, Levin, Gregory).
    four_point = TSR_CURVE_FOUR_POINT,
};

/// Subdivides a polyline of points with `components` values each (stored
/// one point after the other) `levels` times; returns the refined points in
/// the same layout. `tension` is the 4-point scheme's w (ignored by the
/// B-spline).
inline std::vector<double> subdivide_curve(const std::vector<double>& points, size_t components,
                                           bool closed, CurveScheme scheme, uint32_t levels,
                                           double tension = TSR_FOUR_POINT_TENSION) {
    const size_t n = components == 0 ? 0 : points.size() / components;
    if (components != 0 && points.size() % components != 0) {
        throw Error(TSR_ERROR_INVALID_ARGUMENT, "points.size() is not a multiple of components");
    }
    const double* p = points.empty() ? nullptr : points.data();
    const uint32_t c = closed ? 1u : 0u;
    const uint32_t s = static_cast<uint32_t>(scheme);
    size_t count = 0;
    check(tsr_subdivide_curve(p, n, components, c, s, tension, levels, nullptr, 0, &count));
    std::vector<double> out(count * components);
    check(tsr_subdivide_curve(p, n, components, c, s, tension, levels, out.data(), count, &count));
    return out;
}

/// The limit positions of a cubic B-spline control polygon (same layout).
inline std::vector<double> bspline_limit(const std::vector<double>& points, size_t components,
                                         bool closed) {
    if (components != 0 && points.size() % components != 0) {
        throw Error(TSR_ERROR_INVALID_ARGUMENT, "points.size() is not a multiple of components");
    }
    std::vector<double> out(points.size());
    check(tsr_curve_bspline_limit(points.empty() ? nullptr : points.data(),
                                  components == 0 ? 0 : points.size() / components, components,
                                  closed ? 1u : 0u, out.empty() ? nullptr : out.data()));
    return out;
}

/// The modified butterfly scheme applied `levels` times to a triangle mesh
/// (old vertices first, then one per edge in VTK's order; docs/butterfly.md).
inline Surface subdivide_butterfly(const std::vector<std::array<double, 3>>& positions,
                                   const std::vector<std::array<uint32_t, 3>>& triangles,
                                   uint32_t levels) {
    tsr_surface* m = nullptr;
    check(tsr_subdivide_butterfly(positions.empty() ? nullptr : positions.front().data(),
                                  positions.size(),
                                  triangles.empty() ? nullptr : triangles.front().data(),
                                  triangles.size(), levels, &m));
    return Surface(m);
}

// ---- Subdivision limit evaluation -------------------------------------------

/// Result of SubdivEvaluator::evaluate: components values per point.
struct LimitSamples {
    std::vector<double> values, du, dv;
};

/// Owns a tsr_subdiv_evaluator: exact evaluation of the Catmull-Clark limit
/// surface of an attribute at ptex (face, u, v), with derivatives.
class SubdivEvaluator : public detail::Handle<tsr_subdiv_evaluator, tsr_subdiv_evaluator_free> {
public:
    /// Mesh as for tsr_subdiv_refine_catmark (offsets: n_faces + 1 entries),
    /// values: components doubles per vertex. tags/options may be NULL.
    SubdivEvaluator(size_t n_vertices, const std::vector<size_t>& offsets, const std::vector<uint32_t>& indices,
                    const std::vector<double>& values, size_t components, const tsr_subdiv_tags* tags = nullptr,
                    const tsr_subdiv_options* options = nullptr)
        : components_(components) {
        if (offsets.empty()) throw Error(TSR_ERROR_INVALID_ARGUMENT, "offsets is empty");
        if (values.size() != n_vertices * components)
            throw Error(TSR_ERROR_INVALID_ARGUMENT, "values must hold n_vertices * components doubles");
        check(tsr_subdiv_evaluator_create(n_vertices, offsets.data(), offsets.size() - 1, indices.data(), tags,
                                          options, values.data(), components, &handle_, &n_ptex_));
    }
    /// Tag for adopting a handle made by a tsr_subdiv_evaluator_create* call.
    struct Adopt {};
    static constexpr Adopt adopt{};
    /// Takes ownership of `handle` (from tsr_subdiv_evaluator_create_loop).
    SubdivEvaluator(Adopt, tsr_subdiv_evaluator* handle, size_t components, size_t n_ptex) noexcept
        : Handle(handle), components_(components), n_ptex_(n_ptex) {}

    size_t num_ptex_faces() const noexcept { return n_ptex_; }
    size_t components() const noexcept { return components_; }

    /// Evaluates points ptex[i] at (uv[2i], uv[2i+1]).
    LimitSamples evaluate(const std::vector<uint32_t>& ptex, const std::vector<double>& uv) const {
        if (uv.size() != 2 * ptex.size())
            throw Error(TSR_ERROR_INVALID_ARGUMENT, "uv must hold two doubles per ptex face");
        LimitSamples s;
        s.values.resize(ptex.size() * components_);
        s.du.resize(s.values.size());
        s.dv.resize(s.values.size());
        check(tsr_subdiv_evaluate(handle_, ptex.size(), ptex.data(), uv.data(), s.values.data(), s.du.data(),
                                  s.dv.data()));
        return s;
    }

private:
    size_t components_ = 0;
    size_t n_ptex_ = 0;
};

/// A Loop evaluator (tsr_subdiv_evaluator_create_loop): the limit surface
/// of a triangle mesh, one ptex face per triangle, (u, v) with u + v <= 1.
/// Mesh and values as for SubdivEvaluator; tags/options may be NULL.
inline SubdivEvaluator subdiv_evaluator_loop(size_t n_vertices, const std::vector<size_t>& offsets,
                                             const std::vector<uint32_t>& indices, const std::vector<double>& values,
                                             size_t components, const tsr_subdiv_tags* tags = nullptr,
                                             const tsr_subdiv_options* options = nullptr) {
    if (offsets.empty()) throw Error(TSR_ERROR_INVALID_ARGUMENT, "offsets is empty");
    if (values.size() != n_vertices * components)
        throw Error(TSR_ERROR_INVALID_ARGUMENT, "values must hold n_vertices * components doubles");
    tsr_subdiv_evaluator* handle = nullptr;
    size_t n_ptex = 0;
    check(tsr_subdiv_evaluator_create_loop(n_vertices, offsets.data(), offsets.size() - 1, indices.data(), tags,
                                           options, values.data(), components, &handle, &n_ptex));
    return SubdivEvaluator(SubdivEvaluator::adopt, handle, components, n_ptex);
}

// --- Rendering (tsr_renderer, tsr_render_*) --------------------------------

/// A camera (tsr_camera); the default views [-1, 1]^3 as tsr_camera_fit_box.
struct Camera : tsr_camera {
    /// The options' default camera.
    Camera() : tsr_camera(tsr_volume_render_options_default().camera) {}

    /// A copy of a C camera (validated when it is used).
    explicit Camera(const tsr_camera& camera) : tsr_camera(camera) {}

    /// A perspective camera that sees the whole box [lo, hi] from the fixed
    /// direction (2, -3, 2), +z up, 30 degree field of view.
    static Camera fit_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
        Camera c;
        check(tsr_camera_fit_box(lo.data(), hi.data(), &c));
        return c;
    }
};

/// Volume render options, initialised from tsr_volume_render_options_default().
/// A non-empty `transfer_function` (straight RGBA entries in [0, 1], at least
/// 2, spread over tf_range) replaces tf_rgba/tf_count at each render.
struct VolumeRenderOptions : tsr_volume_render_options {
    /// RGBA table of the transfer function; empty: tf_rgba/tf_count as set
    /// (by default the ramp over the grid's range).
    std::vector<std::array<float, 4>> transfer_function;

    VolumeRenderOptions() : tsr_volume_render_options(tsr_volume_render_options_default()) {}

    /// Image size in pixels.
    VolumeRenderOptions& with_size(size_t w, size_t h) {
        width = w;
        height = h;
        return *this;
    }
    /// The camera.
    VolumeRenderOptions& with_camera(const tsr_camera& c) {
        camera = c;
        return *this;
    }
    /// TSR_RENDER_MODE_* (and the isovalue for TSR_RENDER_MODE_ISO).
    VolumeRenderOptions& with_mode(tsr_render_mode m, float iso = 0.5f) {
        mode = m;
        isovalue = iso;
        return *this;
    }
    /// TSR_RENDER_FILTER_*.
    VolumeRenderOptions& with_filter(tsr_render_filter f) {
        filter = f;
        return *this;
    }
    /// A transfer function table over [lo, hi].
    VolumeRenderOptions& with_transfer_function(std::vector<std::array<float, 4>> table, float lo,
                                                float hi) {
        transfer_function = std::move(table);
        tf_range[0] = lo;
        tf_range[1] = hi;
        return *this;
    }
    /// Straight RGBA behind the volume.
    VolumeRenderOptions& with_background(const std::array<float, 4>& rgba) {
        for (size_t k = 0; k < 4; ++k) background[k] = rgba[k];
        return *this;
    }

    /// The C struct for one call, tf_rgba pointing into `transfer_function`
    /// when it is not empty (valid while this object is unchanged).
    tsr_volume_render_options c_options() const {
        tsr_volume_render_options c = *this;
        if (!transfer_function.empty()) {
            c.tf_rgba = transfer_function.front().data();
            c.tf_count = transfer_function.size();
        }
        return c;
    }
};

/// Mesh render options, initialised from tsr_mesh_render_options_default().
struct MeshRenderOptions : tsr_mesh_render_options {
    MeshRenderOptions() : tsr_mesh_render_options(tsr_mesh_render_options_default()) {}

    /// Image size in pixels.
    MeshRenderOptions& with_size(size_t w, size_t h) {
        width = w;
        height = h;
        return *this;
    }
    /// The camera.
    MeshRenderOptions& with_camera(const tsr_camera& c) {
        camera = c;
        return *this;
    }
    /// The surface's straight colour.
    MeshRenderOptions& with_color(const std::array<float, 3>& rgb) {
        for (size_t k = 0; k < 3; ++k) color[k] = rgb[k];
        return *this;
    }
};

/// An RGBA float image, rows top to bottom: pixel (i, j) at rgba[4 (j width + i)].
struct Image {
    size_t width = 0;
    size_t height = 0;
    std::vector<float> rgba;

    /// The RGBA of pixel (i, j) (i < width, j < height).
    std::array<float, 4> pixel(size_t i, size_t j) const {
        const size_t p = 4 * (j * width + i);
        return {rgba[p], rgba[p + 1], rgba[p + 2], rgba[p + 3]};
    }
};

namespace detail {
/// width * height * per_pixel, or an Error when it overflows size_t.
inline size_t image_len(size_t width, size_t height, size_t per_pixel) {
    if (width != 0 && height > SIZE_MAX / per_pixel / width) {
        throw Error(TSR_ERROR_INVALID_ARGUMENT, "the image size overflows size_t");
    }
    return width * height * per_pixel;
}
} // namespace detail

/// A renderer (move-only owner of a tsr_renderer) on one backend: the GPU
/// when available, else the CPU reference renderer. Const member functions
/// may be called concurrently. Every failure throws tessera::Error.
class Renderer : public detail::Handle<tsr_renderer, tsr_renderer_free> {
public:
    /// A renderer on `backend` (TSR_RENDER_BACKEND_*); AUTO falls back to
    /// the CPU reference (notice() says why), GPU throws
    /// Error(TSR_ERROR_NO_DEVICE) when no GPU backend or device exists.
    explicit Renderer(tsr_render_backend backend = TSR_RENDER_BACKEND_AUTO) {
        tsr_render_device_options o = tsr_render_device_options_default();
        o.backend = backend;
        check(tsr_renderer_create(&o, &handle_));
    }

    /// "cpu reference" or the GPU adapter's name.
    std::string name() const { return tsr_renderer_backend_name(handle_); }
    /// The graphics API: "vulkan", "gl", "other" or "cpu".
    std::string api() const { return tsr_renderer_backend_api(handle_); }
    /// Whether it renders on a GPU.
    bool is_gpu() const noexcept { return tsr_renderer_is_gpu(handle_) != 0; }
    /// Why AUTO fell back to the CPU ("" otherwise).
    std::string notice() const { return tsr_renderer_notice(handle_); }

    /// The volume image (RGBA floats composited over the background).
    Image render_volume(const Grid& grid, const VolumeRenderOptions& options = {}) const {
        Image im = blank(options.width, options.height);
        const tsr_volume_render_options c = options.c_options();
        check(tsr_render_volume(handle_, grid.handle(), &c, im.rgba.data(), im.rgba.size()));
        return im;
    }

    /// The volume image quantised to 8-bit RGBA (width * height * 4 bytes).
    std::vector<uint8_t> render_volume_rgba8(const Grid& grid,
                                             const VolumeRenderOptions& options = {}) const {
        std::vector<uint8_t> out(detail::image_len(options.width, options.height, 4));
        const tsr_volume_render_options c = options.c_options();
        check(tsr_render_volume_rgba8(handle_, grid.handle(), &c, out.data(), out.size()));
        return out;
    }

    /// The mesh image; `depth`, when given, receives the ray distance per
    /// pixel (+infinity where uncovered).
    Image render_mesh(const Surface& mesh, const MeshRenderOptions& options = {},
                      std::vector<float>* depth = nullptr) const {
        Image im = blank(options.width, options.height);
        std::vector<float> d(depth ? detail::image_len(options.width, options.height, 1) : 0);
        check(tsr_render_mesh(handle_, mesh.handle(), &options, im.rgba.data(), im.rgba.size(),
                              depth ? d.data() : nullptr, d.size()));
        if (depth) *depth = std::move(d);
        return im;
    }

    /// The volume in front of the opaque mesh (size, camera and background
    /// from `volume`; colour and shading of the surface from `mesh_options`).
    Image render_volume_over_mesh(const Grid& grid, const VolumeRenderOptions& volume,
                                  const Surface& mesh,
                                  const MeshRenderOptions& mesh_options = {}) const {
        Image im = blank(volume.width, volume.height);
        const tsr_volume_render_options c = volume.c_options();
        check(tsr_render_volume_over_mesh(handle_, grid.handle(), &c, mesh.handle(), &mesh_options,
                                          im.rgba.data(), im.rgba.size()));
        return im;
    }

    /// The plane through `point` with normal `normal`, coloured by the
    /// transfer function.
    Image render_slice(const Grid& grid, const VolumeRenderOptions& options,
                       const std::array<double, 3>& point,
                       const std::array<double, 3>& normal) const {
        Image im = blank(options.width, options.height);
        const tsr_volume_render_options c = options.c_options();
        check(tsr_render_slice(handle_, grid.handle(), &c, point.data(), normal.data(),
                               im.rgba.data(), im.rgba.size()));
        return im;
    }

    explicit operator bool() const noexcept { return handle_ != nullptr; }

private:
    static Image blank(size_t width, size_t height) {
        Image im;
        im.width = width;
        im.height = height;
        im.rgba.resize(detail::image_len(width, height, 4));
        return im;
    }

};

// --- Hexahedral meshes and MLCS volumetric subdivision (tsr_hexmesh_*)

/// MLCS options (tsr_mlcs_options): smoothing on, no feature angle by
/// default. Passes wherever the C struct is expected.
struct MlcsOptions : tsr_mlcs_options {
    MlcsOptions() : tsr_mlcs_options(tsr_mlcs_options_default()) {}
    /// Boundary edges sharper than this (degrees, in (0, 180)) become
    /// creases; 0 turns the feature angle off.
    MlcsOptions& with_feature_angle(double degrees) {
        feature_angle = degrees;
        return *this;
    }
    /// false: plain multi-linear subdivision (split only).
    MlcsOptions& with_smooth(bool on) {
        smooth = on ? 1u : 0u;
        return *this;
    }
};

/// Sharp features for MLCS, owning their arrays (0-based vertex indices of
/// the mesh to subdivide): corners, crease edges and crease faces.
struct HexTags {
    std::vector<uint32_t> corners;
    std::vector<std::array<uint32_t, 2>> edges;
    std::vector<std::array<uint32_t, 4>> faces;

    HexTags& corner(uint32_t v) {
        corners.push_back(v);
        return *this;
    }
    HexTags& edge(uint32_t a, uint32_t b) {
        edges.push_back({a, b});
        return *this;
    }
    HexTags& face(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
        faces.push_back({a, b, c, d});
        return *this;
    }

    /// Reads a tags file (corner v / edge a b / face a b c d per line).
    static HexTags load(const std::string& path) {
        tsr_hex_tagset* set = nullptr;
        check(tsr_hex_tags_read(path.c_str(), &set));
        tsr_hex_tags t{};
        const tsr_status s = tsr_hex_tagset_view(set, &t);
        HexTags tags;
        if (s == TSR_OK) {
            tags.corners.assign(t.corners, t.corners + t.n_corners);
            for (size_t i = 0; i < t.n_edges; i++) {
                tags.edge(t.edges[2 * i], t.edges[2 * i + 1]);
            }
            for (size_t i = 0; i < t.n_faces; i++) {
                const uint32_t* f = t.faces + 4 * i;
                tags.face(f[0], f[1], f[2], f[3]);
            }
        }
        tsr_hex_tagset_free(set);
        check(s);
        return tags;
    }

    /// A C view of the arrays, valid while this object is unchanged.
    tsr_hex_tags view() const {
        tsr_hex_tags t{};
        t.n_corners = corners.size();
        t.corners = corners.empty() ? nullptr : corners.data();
        t.n_edges = edges.size();
        t.edges = edges.empty() ? nullptr : edges.front().data();
        t.n_faces = faces.size();
        t.faces = faces.empty() ? nullptr : faces.front().data();
        return t;
    }
};

/// A validated hexahedral mesh (move-only owner of a tsr_hexmesh): hexes in
/// VTK_HEXAHEDRON order, every corner Jacobian positive, named per-vertex
/// attributes. Const member functions may be called concurrently.
class HexMesh : public detail::Handle<tsr_hexmesh, tsr_hexmesh_free> {
public:
    /// An empty object (no handle).
    HexMesh() noexcept = default;
    /// Takes ownership of `handle` (may be NULL).
    explicit HexMesh(tsr_hexmesh* handle) noexcept : Handle(handle) {}

    /// Copies and validates positions and hexes (throws TSR_ERROR_DEGENERATE
    /// for inverted hexes or non-manifold faces).
    static HexMesh create(const std::vector<std::array<double, 3>>& positions,
                          const std::vector<std::array<uint32_t, 8>>& hexes) {
        tsr_hexmesh* m = nullptr;
        check(tsr_hexmesh_create(positions.empty() ? nullptr : positions.front().data(),
                                 positions.size(), hexes.empty() ? nullptr : hexes.front().data(),
                                 hexes.size(), &m));
        return HexMesh(m);
    }
    /// An nx × ny × nz block of cells of size sx × sy × sz from the origin.
    static HexMesh block(size_t nx, size_t ny, size_t nz, double sx = 1.0, double sy = 1.0,
                         double sz = 1.0) {
        tsr_hexmesh* m = nullptr;
        check(tsr_hexmesh_block(nx, ny, nz, sx, sy, sz, &m));
        return HexMesh(m);
    }
    /// An n × n × layers block of unit cells without its m × m corner.
    static HexMesh l_block(size_t n, size_t m, size_t layers) {
        tsr_hexmesh* h = nullptr;
        check(tsr_hexmesh_l_block(n, m, layers, &h));
        return HexMesh(h);
    }
    /// A ring of `sectors` hexes around the z axis, `layers` high.
    static HexMesh ring(size_t sectors, size_t layers) {
        tsr_hexmesh* m = nullptr;
        check(tsr_hexmesh_ring(sectors, layers, &m));
        return HexMesh(m);
    }

    /// Reads a VTK legacy unstructured grid of hexahedra (ASCII or BINARY).
    static HexMesh load_vtk(const std::string& path) {
        tsr_hexmesh* m = nullptr;
        check(tsr_hexmesh_read_vtk(path.c_str(), &m));
        return HexMesh(m);
    }
    /// Writes an ASCII VTK legacy unstructured grid (round-trip doubles).
    void save_vtk(const std::string& path) const {
        check(tsr_hexmesh_write_vtk(handle_, path.c_str()));
    }
    /// Writes the boundary quads as OBJ.
    void save_boundary_obj(const std::string& path) const {
        check(tsr_hexmesh_write_boundary_obj(handle_, path.c_str()));
    }

    size_t num_vertices() const {
        size_t n = 0;
        check(tsr_hexmesh_counts(handle_, &n, nullptr));
        return n;
    }
    size_t num_hexes() const {
        size_t n = 0;
        check(tsr_hexmesh_counts(handle_, nullptr, &n));
        return n;
    }
    /// The positions (copied).
    std::vector<std::array<double, 3>> positions() const {
        std::vector<std::array<double, 3>> p(num_vertices());
        size_t n = 0;
        check(tsr_hexmesh_positions(handle_, p.empty() ? nullptr : p.front().data(), p.size(),
                                    &n));
        return p;
    }
    /// The hexes, VTK_HEXAHEDRON order (copied).
    std::vector<std::array<uint32_t, 8>> hexes() const {
        std::vector<std::array<uint32_t, 8>> h(num_hexes());
        size_t n = 0;
        check(tsr_hexmesh_hexes(handle_, h.empty() ? nullptr : h.front().data(), h.size(), &n));
        return h;
    }

    /// Adds a per-vertex attribute (finite values) under a new name; returns its index.
    uint32_t add_attribute(const std::string& name, const std::vector<double>& values) {
        uint32_t index = 0;
        check(tsr_hexmesh_add_attribute(handle_, name.c_str(),
                                        values.empty() ? nullptr : values.data(), values.size(),
                                        &index));
        return index;
    }
    /// Index of the attribute called `name` (throws if there is none).
    uint32_t attribute_index(const std::string& name) const {
        uint32_t index = 0;
        check(tsr_hexmesh_attribute_index(handle_, name.c_str(), &index));
        return index;
    }
    uint32_t num_attributes() const {
        uint32_t n = 0;
        check(tsr_hexmesh_num_attributes(handle_, &n));
        return n;
    }
    std::string attribute_name(uint32_t index) const {
        const char* name = nullptr;
        check(tsr_hexmesh_attribute(handle_, index, &name, nullptr));
        return name;
    }
    /// The attribute's values (copied).
    std::vector<double> attribute(uint32_t index) const {
        const double* v = nullptr;
        check(tsr_hexmesh_attribute(handle_, index, nullptr, &v));
        return std::vector<double>(v, v + num_vertices());
    }

    /// The smallest corner Jacobian (world units cubed; positive when valid).
    double min_jacobian() const {
        double j = 0.0;
        check(tsr_hexmesh_min_jacobian(handle_, &j));
        return j;
    }
    /// The boundary quads, outward, on the boundary vertices renumbered in
    /// increasing order (see boundary_vertices()).
    Surface boundary() const {
        tsr_surface* s = nullptr;
        check(tsr_hexmesh_boundary(handle_, &s));
        return Surface(s);
    }
    /// The mesh index of each boundary() vertex.
    std::vector<uint32_t> boundary_vertices() const {
        size_t n = 0;
        check(tsr_hexmesh_boundary_vertices(handle_, nullptr, 0, &n));
        std::vector<uint32_t> v(n);
        check(tsr_hexmesh_boundary_vertices(handle_, v.empty() ? nullptr : v.data(), v.size(),
                                            &n));
        return v;
    }

    /// MLCS subdivision, `levels` times (8^levels hexes per input hex).
    HexMesh subdivide(uint32_t levels, const HexTags& tags = HexTags(),
                      const MlcsOptions& options = MlcsOptions()) const {
        const tsr_hex_tags t = tags.view();
        tsr_hexmesh* m = nullptr;
        check(tsr_hexmesh_subdivide(handle_, levels, &t, &options, &m));
        return HexMesh(m);
    }
    /// Each vertex's MLCS dimension (3 interior, 2 surface, 1 crease, 0 corner).
    std::vector<uint8_t> vertex_dimensions(const HexTags& tags = HexTags(),
                                           const MlcsOptions& options = MlcsOptions()) const {
        const tsr_hex_tags t = tags.view();
        std::vector<uint8_t> d(num_vertices());
        check(tsr_hexmesh_vertex_dimensions(handle_, &t, &options, d.empty() ? nullptr : d.data()));
        return d;
    }

    explicit operator bool() const noexcept { return handle_ != nullptr; }

};

} // namespace tessera

#endif // TESSERA_HPP
