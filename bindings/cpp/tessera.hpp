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
} // namespace detail

/// An owned, immutable regular grid (tsr_grid*). Move-only; the handle is
/// released in the destructor. Const methods may be called concurrently.
/// Methods on an empty (moved-from) Grid throw Error(TSR_ERROR_NULL_ARGUMENT).
class Grid {
public:
    /// An empty grid (no handle).
    Grid() noexcept = default;

    /// Takes ownership of `handle` (may be NULL).
    explicit Grid(tsr_grid* handle) noexcept : handle_(handle) {}

    Grid(const Grid&) = delete;
    Grid& operator=(const Grid&) = delete;

    Grid(Grid&& other) noexcept : handle_(other.release()) {}

    Grid& operator=(Grid&& other) noexcept {
        if (this != &other) {
            tsr_grid_free(handle_);
            handle_ = other.release();
        }
        return *this;
    }

    ~Grid() { tsr_grid_free(handle_); }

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
    Values values() const {
        Values v;
        check(tsr_grid_values(handle_, &v.data, &v.size));
        return v;
    }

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

    /// The C handle, still owned by this object (NULL when empty).
    tsr_grid* handle() const noexcept { return handle_; }

    /// Gives up ownership: returns the handle (free it with tsr_grid_free).
    tsr_grid* release() noexcept { return std::exchange(handle_, nullptr); }

    /// Whether this object holds a handle.
    explicit operator bool() const noexcept { return handle_ != nullptr; }

private:
    tsr_grid* handle_ = nullptr;
};

} // namespace tessera

#endif // TESSERA_HPP
