/**
 * @file weft.hpp
 * @brief Header-only C++ RAII wrapper over the weft C API (weft.h); C++14 or later.
 *
 * Every handle of weft.h has a class that owns it (move-only; the destructor frees it):
 * weft::Mesh, weft::Constraints, weft::Solver, weft::Deformer, weft::Cut, weft::Isolines,
 * weft::Net and weft::Garment. Array arguments are weft::span<const T> (pointer + count),
 * built implicitly from any contiguous container with data() and size() (std::vector,
 * std::array, std::span, a CAD tool's own buffer type), a C array, a braced list or
 * {pointer, count}, so nothing is copied into a std::vector first. Array results come as
 * a std::vector, or are written into a caller's weft::span<T> by the overload taking one.
 *
 * Errors, two modes:
 * - With exceptions (the default): every failing call throws weft::Error, which carries
 *   the ::weft_status and the message of weft_last_error_message(); for
 *   WEFT_ERR_OUT_OF_MEMORY it is a weft::OutOfMemory (derived from weft::Error).
 * - Without (compiled with -fno-exceptions, or with WEFT_HPP_NO_EXCEPTIONS defined before
 *   the include): every fallible call returns a weft::result<T> (expected-style:
 *   has_value(), value(), status(), message()) instead of T, and weft::result<void>
 *   instead of nothing; constructors that can fail are replaced by static create()
 *   functions returning weft::result<Class>. WEFT_HPP_EXCEPTIONS is 1 in the first mode
 *   and 0 in the second, for code that supports both.
 *
 * A progress callback is a std::function (any callable); when the compiler has exceptions,
 * one the callback throws cancels the solve and is rethrown from Solver::step /
 * Solver::flatten (it never unwinds through the C library).
 * Thread safety is that of weft.h: one object is used by one thread at a time, distinct
 * objects are independent, const member functions only read.
 */
#ifndef WEFT_HPP
#define WEFT_HPP

#include "weft.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <initializer_list>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
/** 1 when the compiler has exceptions (the callback's exception can be carried across). */
#define WEFT_HPP_HAS_EXCEPTIONS 1
#include <exception>
#else
#define WEFT_HPP_HAS_EXCEPTIONS 0
#endif

#if WEFT_HPP_HAS_EXCEPTIONS && !defined(WEFT_HPP_NO_EXCEPTIONS)
/** 1: failing calls throw weft::Error; 0: they return weft::result. */
#define WEFT_HPP_EXCEPTIONS 1
#else
#define WEFT_HPP_EXCEPTIONS 0
#endif

#if __cplusplus >= 201703L
#define WEFT_HPP_NODISCARD [[nodiscard]]
#else
#define WEFT_HPP_NODISCARD
#endif

namespace weft {

/** A failed weft call: the status code and the library's message. */
class Error : public std::runtime_error {
public:
    Error(weft_status status, const std::string &message)
        : std::runtime_error(std::string(weft_status_name(status)) + ": " + message), status_(status),
          message_(message) {}
    /** The C status code. */
    weft_status status() const noexcept { return status_; }
    /** The library's message (without the status name). */
    const std::string &message() const noexcept { return message_; }

private:
    weft_status status_;
    std::string message_;
};

/** A weft::Error for WEFT_ERR_OUT_OF_MEMORY: a large allocation of the library failed (the
 *  message says what and how many bytes); nothing was created and the objects passed in
 *  are unchanged. Catch it before weft::Error to retry with less (a coarser mesh), or as
 *  weft::Error with the rest. */
class OutOfMemory : public Error {
public:
    explicit OutOfMemory(const std::string &message) : Error(WEFT_ERR_OUT_OF_MEMORY, message) {}
};

#if WEFT_HPP_HAS_EXCEPTIONS
namespace detail {
/** Throws the weft::Error of `status` (weft::OutOfMemory for WEFT_ERR_OUT_OF_MEMORY). */
[[noreturn]] inline void raise(weft_status status, const std::string &message) {
    if (status == WEFT_ERR_OUT_OF_MEMORY) throw OutOfMemory(message);
    throw Error(status, message);
}
} // namespace detail
#endif

/**
 * A non-owning view of `size()` contiguous `T` (std::span for C++14): the array
 * arguments of weft.hpp. Implicitly built from a container with data() and size()
 * (std::vector, std::array, std::span, std::string_view-like buffers), a C array, a
 * braced list (span<const T> only; the list lives until the end of the full expression),
 * or {pointer, count}. A span<T> of a temporary container is refused; span<const T> of
 * one is fine for the duration of the call.
 */
template <class T>
class span {
    template <class U>
    using compatible = std::is_convertible<U (*)[], T (*)[]>;

public:
    using element_type = T;
    using value_type = typename std::remove_cv<T>::type;
    using size_type = std::size_t;
    using pointer = T *;
    using iterator = T *;

    constexpr span() noexcept = default;
    /** `count` elements from `data` (a pointer; a literal 0 is refused). */
    template <class P, typename std::enable_if<std::is_pointer<P>::value &&
                                                   compatible<typename std::remove_pointer<P>::type>::value,
                                               int>::type = 0>
    constexpr span(P data, std::size_t count) noexcept : data_(data), size_(count) {}
    /** A C array. */
    template <class U, std::size_t N, typename std::enable_if<compatible<U>::value, int>::type = 0>
    constexpr span(U (&array)[N]) noexcept : data_(array), size_(N) {}
    /** Any contiguous container with data() and size(). */
    template <class C, class P = decltype(std::declval<C &>().data()),
              class = decltype(std::declval<C &>().size()),
              typename std::enable_if<!std::is_same<typename std::decay<C>::type, span>::value &&
                                          (std::is_const<T>::value || std::is_lvalue_reference<C>::value) &&
                                          std::is_pointer<P>::value &&
                                          compatible<typename std::remove_pointer<P>::type>::value,
                                      int>::type = 0>
    constexpr span(C &&container) noexcept(noexcept(container.data()) && noexcept(container.size()))
        : data_(container.data()), size_(static_cast<std::size_t>(container.size())) {}
    /** A braced list, e.g. `{0, 1, 2}` (span<const T> only). */
    // The list's array lives until the end of the full expression holding the call that
    // takes the span, which is all a span argument needs; GCC warns about the member
    // outliving it in general (-Winit-list-lifetime), so the warning is off here only.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 9
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Winit-list-lifetime"
#endif
    template <class U = T, typename std::enable_if<std::is_const<U>::value, int>::type = 0>
    constexpr span(std::initializer_list<value_type> list) noexcept : data_(list.begin()), size_(list.size()) {}
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 9
#pragma GCC diagnostic pop
#endif

    constexpr T *data() const noexcept { return data_; }
    constexpr std::size_t size() const noexcept { return size_; }
    constexpr bool empty() const noexcept { return size_ == 0; }
    constexpr T *begin() const noexcept { return data_; }
    constexpr T *end() const noexcept { return data_ + size_; }
    constexpr T &operator[](std::size_t i) const noexcept { return data_[i]; }

private:
    T *data_ = nullptr;
    std::size_t size_ = 0;
};

/**
 * The outcome of a fallible call without exceptions (expected-style): a T, or the
 * ::weft_status with the library's message. value() of a failure throws weft::Error when
 * the compiler has exceptions and calls std::abort() otherwise; operator* and operator->
 * do not check.
 */
template <class T>
class WEFT_HPP_NODISCARD result {
public:
    using value_type = T;
    /** Success. */
    result(T value) : has_(true) { ::new (static_cast<void *>(&value_)) T(std::move(value)); }
    /** Failure: `status` (not WEFT_OK) and its message. */
    result(weft_status status, std::string message) : status_(status), message_(std::move(message)) {}
    result(const result &other) : has_(other.has_), status_(other.status_), message_(other.message_) {
        if (has_) ::new (static_cast<void *>(&value_)) T(other.value_);
    }
    result(result &&other) noexcept(std::is_nothrow_move_constructible<T>::value)
        : has_(other.has_), status_(other.status_), message_(std::move(other.message_)) {
        if (has_) ::new (static_cast<void *>(&value_)) T(std::move(other.value_));
    }
    result &operator=(const result &other) {
        if (this != &other) {
            reset();
            has_ = other.has_;
            status_ = other.status_;
            message_ = other.message_;
            if (has_) ::new (static_cast<void *>(&value_)) T(other.value_);
        }
        return *this;
    }
    result &operator=(result &&other) noexcept(std::is_nothrow_move_constructible<T>::value) {
        if (this != &other) {
            reset();
            has_ = other.has_;
            status_ = other.status_;
            message_ = std::move(other.message_);
            if (has_) ::new (static_cast<void *>(&value_)) T(std::move(other.value_));
        }
        return *this;
    }
    ~result() { reset(); }

    bool has_value() const noexcept { return has_; }
    explicit operator bool() const noexcept { return has_; }
    /** WEFT_OK on success. */
    weft_status status() const noexcept { return status_; }
    /** The library's message; empty on success. */
    const std::string &message() const noexcept { return message_; }
    T &value() & {
        ensure();
        return value_;
    }
    const T &value() const & {
        ensure();
        return value_;
    }
    T &&value() && {
        ensure();
        return std::move(value_);
    }
    /** The value, or `fallback` for a failure. */
    template <class U>
    T value_or(U &&fallback) const & {
        return has_ ? value_ : static_cast<T>(std::forward<U>(fallback));
    }
    T &operator*() & noexcept { return value_; }
    const T &operator*() const & noexcept { return value_; }
    T &&operator*() && noexcept { return std::move(value_); }
    T *operator->() noexcept { return &value_; }
    const T *operator->() const noexcept { return &value_; }

private:
    void reset() noexcept {
        if (has_) value_.~T();
        has_ = false;
    }
    void ensure() const {
        if (!has_) {
#if WEFT_HPP_HAS_EXCEPTIONS
            detail::raise(status_, message_);
#else
            std::abort();
#endif
        }
    }

    union {
        T value_;
    };
    bool has_ = false;
    weft_status status_ = WEFT_OK;
    std::string message_;
};

/** The outcome of a fallible call that returns nothing. */
template <>
class WEFT_HPP_NODISCARD result<void> {
public:
    using value_type = void;
    /** Success. */
    result() = default;
    /** Failure: `status` (not WEFT_OK) and its message. */
    result(weft_status status, std::string message) : status_(status), message_(std::move(message)) {}
    bool has_value() const noexcept { return status_ == WEFT_OK; }
    explicit operator bool() const noexcept { return has_value(); }
    weft_status status() const noexcept { return status_; }
    const std::string &message() const noexcept { return message_; }
    /** Nothing on success; a failure throws weft::Error (aborts without exceptions). */
    void value() const {
        if (!has_value()) {
#if WEFT_HPP_HAS_EXCEPTIONS
            detail::raise(status_, message_);
#else
            std::abort();
#endif
        }
    }

private:
    weft_status status_ = WEFT_OK;
    std::string message_;
};

namespace detail {
/** WEFT_OK, or the status with the calling thread's weft_last_error_message(). */
inline result<void> outcome(weft_status status) {
    if (status == WEFT_OK) return result<void>();
    return result<void>(status, weft_last_error_message());
}

/** The value `make()` builds once `status` is WEFT_OK, or the failure. */
template <class T, class Make>
result<T> then(weft_status status, Make make) {
    if (status != WEFT_OK) return result<T>(status, weft_last_error_message());
    return result<T>(make());
}

/** A failure detected on the C++ side (no C call was made). */
template <class T>
result<T> refuse(const char *message) {
    return result<T>(WEFT_ERR_INVALID_ARGUMENT, message);
}

/** A non-null pointer for a C array argument: `fallback` when the span has none, so that
 *  an empty array gets the library's own diagnosis rather than WEFT_ERR_NULL_ARGUMENT. */
template <class T>
T *ptr(span<T> s, typename std::remove_const<T>::type &fallback) noexcept {
    return s.data() != nullptr ? s.data() : &fallback;
}

/** `rows x width` values written by `fill(pointer, rows)` into a new vector. */
template <class T, class Fill>
result<std::vector<T>> collect(std::size_t rows, std::size_t width, Fill fill) {
    std::vector<T> out(rows * width);
    T one{};
    weft_status status = fill(out.empty() ? &one : out.data(), rows);
    if (status != WEFT_OK) return result<std::vector<T>>(status, weft_last_error_message());
    return result<std::vector<T>>(std::move(out));
}

#if WEFT_HPP_EXCEPTIONS
/** A fallible call's return type: T (throwing weft::Error) with exceptions. */
template <class T>
using ret = T;
/** A chainable setter's return type: the object itself with exceptions. */
template <class T>
using chain = T &;
template <class T>
T finish(result<T> &&r) {
    return std::move(r).value();
}
inline void finish(result<void> &&r) { r.value(); }
template <class T>
T &chained(T &self, result<void> &&r) {
    r.value();
    return self;
}
#else
/** A fallible call's return type: weft::result<T> without exceptions. */
template <class T>
using ret = result<T>;
/** A chainable setter's return type: weft::result<void> without exceptions. */
template <class T>
using chain = result<void>;
template <class T>
result<T> finish(result<T> &&r) {
    return std::move(r);
}
template <class T>
result<void> chained(T &, result<void> &&r) {
    return std::move(r);
}
#endif

/** A call's status in the error mode of the build: throws weft::Error with exceptions,
 *  returns the weft::result<void> without. */
inline ret<void> check(weft_status status) { return finish(outcome(status)); }

/** Move-only owner of a C handle released by Free. */
template <typename T, void (*Free)(T *)>
class Handle {
public:
    Handle() = default;
    explicit Handle(T *raw) noexcept : raw_(raw) {}
    Handle(const Handle &) = delete;
    Handle &operator=(const Handle &) = delete;
    Handle(Handle &&other) noexcept : raw_(std::exchange(other.raw_, nullptr)) {}
    Handle &operator=(Handle &&other) noexcept {
        if (this != &other) {
            Free(raw_);
            raw_ = std::exchange(other.raw_, nullptr);
        }
        return *this;
    }
    ~Handle() { Free(raw_); }
    /** The C handle (still owned by this object). */
    T *get() const noexcept { return raw_; }

private:
    T *raw_ = nullptr;
};

/** Aborts (the only report possible without exceptions) when a constructor that can fail
 *  only for lack of memory fails; throws weft::Error with exceptions. */
inline void constructed(weft_status status) {
#if WEFT_HPP_EXCEPTIONS
    finish(outcome(status));
#else
    if (status != WEFT_OK) std::abort();
#endif
}
} // namespace detail

/** The library version string, e.g. "0.1.0". */
inline std::string version() { return weft_version(); }

/** The name of a status code, e.g. "WEFT_ERR_INVALID_MESH" (weft_status_name). */
inline const char *status_name(weft_status status) noexcept { return weft_status_name(status); }

/** The message of the most recent failed weft call on this thread ("" if none). weft::Error
 *  and weft::result carry their own copy; this is for code mixing in direct C calls. */
inline std::string last_error_message() { return weft_last_error_message(); }

/** Sets the number of threads weft computes with in this process (0 = automatic, 1 = the
 *  calling thread only, no pool); see weft_set_threads. Fails above 4096. */
inline detail::ret<void> set_threads(std::size_t threads) {
    return detail::finish(detail::outcome(weft_set_threads(threads)));
}

/** The number of threads the next call computes with (never 0). */
inline std::size_t threads() { return weft_threads(); }

/** The default solver options (weft_solver_options_default). */
inline weft_solver_options solver_options_default() { return weft_solver_options_default(); }

/** The default deformer options (weft_deformer_options_default). */
inline weft_deformer_options deformer_options_default() { return weft_deformer_options_default(); }

/** The default garment options (weft_garment_options_default). */
inline weft_garment_options garment_options_default() { return weft_garment_options_default(); }

/**
 * A mesh's buffers as the host holds them (weft_mesh_desc, after xatlas' MeshDecl), for
 * Mesh(const MeshDesc &) / Mesh::create(const MeshDesc &): positions float or double,
 * corner indices uint16_t or uint32_t, each row of 3 at a byte stride (0 = packed), so the
 * position field of an interleaved vertex buffer and a 16-bit index buffer go in as they
 * are (the library converts exactly: float to double, 16 to 32 bits, bit for bit the mesh
 * of the same values packed). The span given is the buffer from the first row's first
 * value on (for an interleaved buffer: from the position field of vertex 0 to the end);
 * the row count is what fits in it, or `count` when given, which the span must cover
 * (checked before the call). Only pointers are kept: the buffers must outlive the call
 * that builds the mesh, not the mesh (which copies them).
 */
class MeshDesc {
public:
    /** Every row that fits in `values`, by default. */
    static constexpr std::size_t all = static_cast<std::size_t>(-1);

    MeshDesc() = default;
    /** Packed double positions and uint32_t indices, as Mesh(positions, triangles). */
    MeshDesc(span<const double> packed_positions, span<const std::uint32_t> packed_triangles) {
        positions(packed_positions);
        indices(packed_triangles);
    }
    /** Vertex v's x y z: the 3 doubles at byte offset v * stride of `values`. */
    MeshDesc &positions(span<const double> values, std::size_t stride = 0, std::size_t count = all) {
        return set_positions(values.data(), values.size(), sizeof(double), WEFT_SCALAR_TYPE_F64, stride, count);
    }
    /** Vertex v's x y z: the 3 floats at byte offset v * stride of `values`. */
    MeshDesc &positions(span<const float> values, std::size_t stride = 0, std::size_t count = all) {
        return set_positions(values.data(), values.size(), sizeof(float), WEFT_SCALAR_TYPE_F32, stride, count);
    }
    /** Triangle t's corners: the 3 uint32_t at byte offset t * stride of `values`. */
    MeshDesc &indices(span<const std::uint32_t> values, std::size_t stride = 0, std::size_t count = all) {
        return set_indices(values.data(), values.size(), sizeof(std::uint32_t), WEFT_INDEX_TYPE_U32, stride, count);
    }
    /** Triangle t's corners: the 3 uint16_t at byte offset t * stride of `values`. */
    MeshDesc &indices(span<const std::uint16_t> values, std::size_t stride = 0, std::size_t count = all) {
        return set_indices(values.data(), values.size(), sizeof(std::uint16_t), WEFT_INDEX_TYPE_U16, stride, count);
    }
    std::size_t vertex_count() const noexcept { return desc_.vertex_count; }
    std::size_t triangle_count() const noexcept { return desc_.triangle_count; }
    /** The C struct (pointing into the host's buffers). */
    const weft_mesh_desc &get() const noexcept { return desc_; }
    /** Empty when the spans cover the counts; otherwise what create() is refused with. */
    const std::string &problem() const noexcept { return problem_; }

private:
    // The rows of `size` elements from `data` at `stride` bytes: all that fit, or `count`
    // when the span covers it (otherwise `problem_` says so). A stride below one row is
    // left to the library, which names the field.
    std::size_t rows(std::size_t size, std::size_t element, std::size_t stride, std::size_t count, const char *what) {
        const std::size_t row = 3 * element, step = stride == 0 ? row : stride;
        const std::size_t bytes = size * element;
        const std::size_t fit = bytes < row ? 0 : (step < row ? 1 : (bytes - row) / step + 1);
        if (count == all) return fit;
        if (count > fit && step >= row && problem_.empty()) {
            problem_ = std::string(what) + ": " + std::to_string(count) + " rows at a stride of " +
                       std::to_string(step) + " bytes need more than the " + std::to_string(size) +
                       " values given";
        }
        return count;
    }
    MeshDesc &set_positions(const void *data, std::size_t size, std::size_t element, weft_scalar_type type,
                            std::size_t stride, std::size_t count) {
        desc_.positions = data;
        desc_.position_type = type;
        desc_.position_stride = stride;
        desc_.vertex_count = rows(size, element, stride, count, "positions");
        return *this;
    }
    MeshDesc &set_indices(const void *data, std::size_t size, std::size_t element, weft_index_type type,
                          std::size_t stride, std::size_t count) {
        desc_.indices = data;
        desc_.index_type = type;
        desc_.index_stride = stride;
        desc_.triangle_count = rows(size, element, stride, count, "indices");
        return *this;
    }
    weft_mesh_desc desc_{};
    std::string problem_;
};

/** An immutable triangle mesh. */
class Mesh {
public:
#if WEFT_HPP_EXCEPTIONS
    /** From flat arrays: positions 3 doubles per vertex, triangles 3 indices per face. */
    Mesh(span<const double> positions, span<const std::uint32_t> triangles)
        : Mesh(make(positions, triangles).value()) {}
    /** From a host's buffers (float or double positions, 16- or 32-bit indices, strides;
     *  weft_mesh_new_ex). */
    explicit Mesh(const MeshDesc &desc) : Mesh(make(desc).value()) {}
#endif
    /** As the constructor, for either error mode. */
    static detail::ret<Mesh> create(span<const double> positions, span<const std::uint32_t> triangles) {
        return detail::finish(make(positions, triangles));
    }
    /** As the constructor from a MeshDesc, for either error mode. */
    static detail::ret<Mesh> create(const MeshDesc &desc) { return detail::finish(make(desc)); }
    /** Reads an OBJ, OFF or STL file, chosen by the extension (weft_mesh_from_file). */
    static detail::ret<Mesh> from_file(const std::string &path) {
        weft_mesh *raw = nullptr;
        weft_status status = weft_mesh_from_file(path.c_str(), &raw);
        return detail::finish(detail::then<Mesh>(status, [&] { return Mesh(raw); }));
    }
    /** Reads a Wavefront OBJ file whatever its extension (weft_mesh_from_obj). */
    static detail::ret<Mesh> from_obj(const std::string &path) {
        weft_mesh *raw = nullptr;
        weft_status status = weft_mesh_from_obj(path.c_str(), &raw);
        return detail::finish(detail::then<Mesh>(status, [&] { return Mesh(raw); }));
    }
    std::size_t vertex_count() const noexcept { return weft_mesh_vertex_count(handle_.get()); }
    std::size_t triangle_count() const noexcept { return weft_mesh_triangle_count(handle_.get()); }
    /** The first problem that prevents flattening (not a disk, degenerate, ...). */
    detail::ret<void> validate() const { return detail::finish(detail::outcome(weft_mesh_validate(handle_.get()))); }
    /** Positions, 3 doubles per vertex. */
    detail::ret<std::vector<double>> positions() const {
        return detail::finish(detail::collect<double>(vertex_count(), 3, [&](double *out, std::size_t n) {
            return weft_mesh_get_positions(handle_.get(), out, n);
        }));
    }
    /** Writes the positions into `out` (3 doubles per vertex, at least vertex_count() rows). */
    detail::ret<void> positions(span<double> out) const {
        double one = 0.0;
        return detail::finish(detail::outcome(weft_mesh_get_positions(handle_.get(), detail::ptr(out, one), out.size() / 3)));
    }
    /** Triangles, 3 indices per face. */
    detail::ret<std::vector<std::uint32_t>> triangles() const {
        return detail::finish(detail::collect<std::uint32_t>(triangle_count(), 3, [&](std::uint32_t *out, std::size_t n) {
            return weft_mesh_get_triangles(handle_.get(), out, n);
        }));
    }
    /** Writes the triangles into `out` (3 indices per face, at least triangle_count() rows). */
    detail::ret<void> triangles(span<std::uint32_t> out) const {
        std::uint32_t one = 0;
        return detail::finish(detail::outcome(weft_mesh_get_triangles(handle_.get(), detail::ptr(out, one), out.size() / 3)));
    }
    /** The C handle (owned by this object). */
    const weft_mesh *get() const noexcept { return handle_.get(); }

private:
    friend class Cut;
    using Handle = detail::Handle<weft_mesh, weft_mesh_free>;
    explicit Mesh(weft_mesh *raw) : handle_(raw) {}
    static result<Mesh> make(span<const double> positions, span<const std::uint32_t> triangles) {
        if (positions.size() % 3 != 0 || triangles.size() % 3 != 0) {
            return detail::refuse<Mesh>("positions and triangles must hold whole rows of 3");
        }
        double p = 0.0;
        std::uint32_t t = 0;
        weft_mesh *raw = nullptr;
        weft_status status = weft_mesh_new(detail::ptr(positions, p), positions.size() / 3, detail::ptr(triangles, t),
                                           triangles.size() / 3, &raw);
        return detail::then<Mesh>(status, [&] { return Mesh(raw); });
    }
    static result<Mesh> make(const MeshDesc &desc) {
        if (!desc.problem().empty()) return result<Mesh>(WEFT_ERR_INVALID_ARGUMENT, desc.problem());
        weft_mesh *raw = nullptr;
        weft_status status = weft_mesh_new_ex(&desc.get(), &raw);
        return detail::then<Mesh>(status, [&] { return Mesh(raw); });
    }
    Handle handle_;
};

/** Pins and yarn lines. */
class Constraints {
public:
    /** An empty set (fails only for lack of memory: throws, or aborts without exceptions). */
    Constraints() {
        weft_constraints *raw = nullptr;
        detail::constructed(weft_constraints_new(&raw));
        handle_ = Handle(raw);
    }
    /** As the constructor, with the failure as a result. */
    static detail::ret<Constraints> create() {
        weft_constraints *raw = nullptr;
        weft_status status = weft_constraints_new(&raw);
        return detail::finish(detail::then<Constraints>(status, [&] { return Constraints(raw); }));
    }
    /** Pins vertex at (u, v). */
    detail::chain<Constraints> pin_uv(std::uint32_t vertex, double u, double v) {
        return detail::chained(*this, detail::outcome(weft_constraints_pin_uv(handle_.get(), vertex, u, v)));
    }
    /** The vertices share one u coordinate. */
    detail::chain<Constraints> same_u(span<const std::uint32_t> vertices) {
        std::uint32_t one = 0;
        return detail::chained(
            *this, detail::outcome(weft_constraints_same_u(handle_.get(), detail::ptr(vertices, one), vertices.size())));
    }
    /** The vertices share one v coordinate. */
    detail::chain<Constraints> same_v(span<const std::uint32_t> vertices) {
        std::uint32_t one = 0;
        return detail::chained(
            *this, detail::outcome(weft_constraints_same_v(handle_.get(), detail::ptr(vertices, one), vertices.size())));
    }
    /** The warp through `vertex` (-1: the vertex nearest the area centroid) runs along
     *  (x, y, z) projected onto the surface, u increasing along it. */
    detail::chain<Constraints> set_grain(double x, double y, double z, std::int64_t vertex = -1) {
        return detail::chained(*this, detail::outcome(weft_constraints_set_grain(handle_.get(), x, y, z, vertex)));
    }
    /** The vertices (an edge path) are one warp yarn. */
    detail::chain<Constraints> set_grain_curve(span<const std::uint32_t> vertices) {
        std::uint32_t one = 0;
        return detail::chained(*this, detail::outcome(weft_constraints_set_grain_curve(
                                          handle_.get(), detail::ptr(vertices, one), vertices.size())));
    }
    /** Removes the grain and the grain curve. */
    detail::chain<Constraints> clear_grain() {
        return detail::chained(*this, detail::outcome(weft_constraints_clear_grain(handle_.get())));
    }
    /** The C handle (owned by this object). */
    const weft_constraints *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_constraints, weft_constraints_free>;
    explicit Constraints(weft_constraints *raw) : handle_(raw) {}
    Handle handle_;
};

/** Progress callback: (iteration, objective) -> true to continue, false to cancel. */
using Progress = std::function<bool(std::uint32_t, double)>;

/** A flattening in progress. */
class Solver {
public:
#if WEFT_HPP_EXCEPTIONS
    /** Options start from weft_solver_options_default(); their progress fields are ignored
     *  (use set_progress). */
    explicit Solver(const Mesh &mesh, const Constraints *constraints = nullptr,
                    weft_solver_options options = weft_solver_options_default())
        : Solver(make(mesh, constraints, options).value()) {}
    Solver(const Mesh &mesh, const Constraints &constraints,
           weft_solver_options options = weft_solver_options_default())
        : Solver(mesh, &constraints, options) {}
#endif
    /** As the constructors, for either error mode. */
    static detail::ret<Solver> create(const Mesh &mesh, const Constraints *constraints = nullptr,
                                      weft_solver_options options = weft_solver_options_default()) {
        return detail::finish(make(mesh, constraints, options));
    }
    static detail::ret<Solver> create(const Mesh &mesh, const Constraints &constraints,
                                      weft_solver_options options = weft_solver_options_default()) {
        return detail::finish(make(mesh, &constraints, options));
    }
    Solver(Solver &&) noexcept = default;
    Solver &operator=(Solver &&) noexcept = default;

    /** Sets (or, with an empty function, removes) the progress callback. */
    void set_progress(Progress progress) { progress_ = std::move(progress); }
    /** The stop rule of the following step() / flatten() calls (default
     *  WEFT_STOP_RULE_QUALITY; WEFT_STOP_RULE_MOTION is the paper's rule). */
    detail::ret<void> set_stop_rule(weft_stop_rule rule) {
        return detail::finish(detail::outcome(weft_solver_set_stop_rule(handle_.get(), rule)));
    }
    /** Switches the injectivity safeguards (on by default; false = the paper's
     *  unconstrained iterations, which may fold); see weft_solver_set_injective. */
    detail::ret<void> set_injective(bool injective) {
        return detail::finish(detail::outcome(weft_solver_set_injective(handle_.get(), injective)));
    }
    /** Starts (again) from the LSCM flattening. */
    detail::ret<void> init_lscm() { return detail::finish(detail::outcome(weft_solver_init_lscm(handle_.get()))); }
    /** Starts from the net draped along the grain; fails without a grain. */
    detail::ret<void> init_drape() { return detail::finish(detail::outcome(weft_solver_init_drape(handle_.get()))); }
    /** Warm start: 2 doubles per vertex. */
    detail::ret<void> set_uv(span<const double> uv) {
        if (uv.size() % 2 != 0) {
            return detail::finish(detail::refuse<void>("uv must hold 2 values per vertex"));
        }
        double one = 0.0;
        return detail::finish(detail::outcome(weft_solver_set_uv(handle_.get(), detail::ptr(uv, one), uv.size() / 2)));
    }
    /** Up to `iterations` iterations; fails with WEFT_ERR_CANCELLED when the callback
     *  returned false, and rethrows an exception the callback threw. */
    detail::ret<weft_report> step(std::uint32_t iterations) {
        return detail::finish(run([&](weft_report *r) { return weft_solver_step(handle_.get(), iterations, r); }));
    }
    /** Iterates until converged or max_iterations. */
    detail::ret<weft_report> flatten() {
        return detail::finish(run([&](weft_report *r) { return weft_solver_flatten(handle_.get(), r); }));
    }
    std::size_t vertex_count() const noexcept { return weft_solver_vertex_count(handle_.get()); }
    std::size_t triangle_count() const noexcept { return weft_solver_triangle_count(handle_.get()); }
    std::uint32_t iterations() const noexcept { return weft_solver_iterations(handle_.get()); }
    /** The current uv, 2 doubles per vertex; fails before the first start (no uv yet). */
    detail::ret<std::vector<double>> uv() const {
        return detail::finish(detail::collect<double>(vertex_count(), 2, [&](double *out, std::size_t n) {
            return weft_solver_get_uv(handle_.get(), out, n);
        }));
    }
    /** Writes the current uv into `out` (2 doubles per vertex, at least vertex_count() rows). */
    detail::ret<void> uv(span<double> out) const {
        double one = 0.0;
        return detail::finish(detail::outcome(weft_solver_get_uv(handle_.get(), detail::ptr(out, one), out.size() / 2)));
    }
    /** The Chebyshev error summary of the current uv. */
    detail::ret<weft_error_summary> error() const {
        weft_error_summary out{};
        weft_status status = weft_solver_error(handle_.get(), &out);
        return detail::finish(detail::then<weft_error_summary>(status, [&] { return out; }));
    }
    /** Pairs of outline edges of the current uv that cross or touch (the piece overlaps
     *  itself); fails before the first start (no uv yet). */
    detail::ret<std::uint32_t> overlaps() const {
        std::uint32_t out = 0;
        weft_status status = weft_solver_overlaps(handle_.get(), &out);
        return detail::finish(detail::then<std::uint32_t>(status, [&] { return out; }));
    }
    /** Where the warp runs against the grain; fails without a grain or before a start. */
    detail::ret<weft_grain_report> grain() const {
        weft_grain_report out{};
        weft_status status = weft_solver_grain(handle_.get(), &out);
        return detail::finish(detail::then<weft_grain_report>(status, [&] { return out; }));
    }
    /** The Chebyshev error D^2 of every face. */
    detail::ret<std::vector<double>> face_errors() const {
        return detail::finish(detail::collect<double>(triangle_count(), 1, [&](double *out, std::size_t n) {
            return weft_solver_face_errors(handle_.get(), out, n);
        }));
    }
    detail::ret<void> face_errors(span<double> out) const {
        double one = 0.0;
        return detail::finish(detail::outcome(weft_solver_face_errors(handle_.get(), detail::ptr(out, one), out.size())));
    }
    /** The shear angle |90 deg - yarn angle| of every face, degrees. */
    detail::ret<std::vector<double>> shear_angles() const {
        return detail::finish(detail::collect<double>(triangle_count(), 1, [&](double *out, std::size_t n) {
            return weft_solver_shear_angles(handle_.get(), out, n);
        }));
    }
    detail::ret<void> shear_angles(span<double> out) const {
        double one = 0.0;
        return detail::finish(detail::outcome(weft_solver_shear_angles(handle_.get(), detail::ptr(out, one), out.size())));
    }
    /** The fabric measures of every face. */
    detail::ret<std::vector<weft_face_metrics>> face_metrics() const {
        return detail::finish(
            detail::collect<weft_face_metrics>(triangle_count(), 1, [&](weft_face_metrics *out, std::size_t n) {
                return weft_solver_face_metrics(handle_.get(), out, n);
            }));
    }
    detail::ret<void> face_metrics(span<weft_face_metrics> out) const {
        weft_face_metrics one{};
        return detail::finish(detail::outcome(weft_solver_face_metrics(handle_.get(), detail::ptr(out, one), out.size())));
    }
    /** The number of entries objective_history() holds. */
    std::size_t objective_history_count() const noexcept {
        return weft_solver_objective_history_count(handle_.get());
    }
    /** The same as objective_history_count() (the name of 0.1.0). */
    std::size_t objective_history_length() const noexcept { return objective_history_count(); }
    /** The objective of the start uv, then one per iteration since the last start. */
    detail::ret<std::vector<double>> objective_history() const {
        return detail::finish(detail::collect<double>(objective_history_count(), 1, [&](double *out, std::size_t n) {
            return weft_solver_objective_history(handle_.get(), out, n);
        }));
    }
    detail::ret<void> objective_history(span<double> out) const {
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_solver_objective_history(handle_.get(), detail::ptr(out, one), out.size())));
    }
    /** The C handle (owned by this object). */
    weft_solver *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_solver, weft_solver_free>;
    explicit Solver(weft_solver *raw) : handle_(raw) {}

    static result<Solver> make(const Mesh &mesh, const Constraints *constraints, weft_solver_options options) {
        options.progress = nullptr;
        options.user_data = nullptr;
        weft_solver *raw = nullptr;
        weft_status status = weft_solver_new(mesh.get(), constraints ? constraints->get() : nullptr, &options, &raw);
        return detail::then<Solver>(status, [&] { return Solver(raw); });
    }

    struct Trampoline {
        const Progress *progress = nullptr;
#if WEFT_HPP_HAS_EXCEPTIONS
        std::exception_ptr exception;
#endif
        static int call(std::uint32_t iteration, double objective, void *user_data) noexcept {
            auto *self = static_cast<Trampoline *>(user_data);
#if WEFT_HPP_HAS_EXCEPTIONS
            try {
                return (*self->progress)(iteration, objective) ? 0 : 1;
            } catch (...) {
                self->exception = std::current_exception();
                return 1;
            }
#else
            return (*self->progress)(iteration, objective) ? 0 : 1;
#endif
        }
    };

    template <typename Call>
    result<weft_report> run(Call call) {
        Trampoline trampoline;
        trampoline.progress = &progress_;
        if (progress_) {
            result<void> set = detail::outcome(weft_solver_set_progress(handle_.get(), &Trampoline::call, &trampoline));
            if (!set) return result<weft_report>(set.status(), set.message());
        }
        weft_report report{};
        weft_status status = call(&report);
        if (progress_) {
            (void)weft_solver_set_progress(handle_.get(), nullptr, nullptr);
        }
#if WEFT_HPP_HAS_EXCEPTIONS
        if (trampoline.exception) {
            std::rethrow_exception(trampoline.exception);
        }
#endif
        return detail::then<weft_report>(status, [&] { return report; });
    }

    Handle handle_;
    Progress progress_;
};

/** One seam pair of a cut (weft_cut_get_seam_pairs): the original edge a -> b and the cut
 *  vertices of a and b on its left (the face running a -> b) and right side. */
struct CutSeamPair {
    std::uint32_t a, b, left_a, left_b, right_a, right_b;
};

/** One seam of a cut (weft_cut_get_seams): its range of seam pairs, and whether the user
 *  gave it (false: an automatic cut). */
struct CutSeam {
    std::size_t first_pair, pair_count;
    bool is_user;
};

/** One seam's lengths in a flattening of the cut mesh (weft_cut_seam_report). */
struct CutSeamReport {
    double length_3d, uv_length_left, uv_length_right, difference;
};

/** A mesh cut open into a disk, with the way back to the original (weft_cut). */
class Cut {
public:
    /** Cuts `mesh` open into a disk automatically (weft_mesh_cut_to_disk). */
    static detail::ret<Cut> to_disk(const Mesh &mesh) {
        weft_cut *raw = nullptr;
        weft_status status = weft_mesh_cut_to_disk(mesh.get(), &raw);
        return detail::finish(detail::then<Cut>(status, [&] { return Cut(raw); }));
    }
    /** Cuts along user seams given as in weft_mesh_cut_along: seam i is the next
     *  `seam_lengths[i]` vertices of `seam_vertices`; `complete_to_disk` adds automatic
     *  cuts until the mesh is a disk. */
    static detail::ret<Cut> along(const Mesh &mesh, span<const std::uint32_t> seam_vertices,
                                  span<const std::size_t> seam_lengths, bool complete_to_disk) {
        return detail::finish(make_along(mesh, seam_vertices, seam_lengths, complete_to_disk));
    }
    /** Cuts along user seams, one vertex path each (a closed seam repeats its first vertex). */
    static detail::ret<Cut> along(const Mesh &mesh, const std::vector<std::vector<std::uint32_t>> &seams,
                                  bool complete_to_disk) {
        std::vector<std::uint32_t> vertices;
        std::vector<std::size_t> lengths;
        for (const std::vector<std::uint32_t> &seam : seams) {
            vertices.insert(vertices.end(), seam.begin(), seam.end());
            lengths.push_back(seam.size());
        }
        return detail::finish(make_along(mesh, vertices, lengths, complete_to_disk));
    }
    /** The cut mesh (a copy): flatten it like any mesh. */
    detail::ret<Mesh> mesh() const {
        weft_mesh *raw = nullptr;
        weft_status status = weft_cut_get_mesh(handle_.get(), &raw);
        return detail::finish(detail::then<Mesh>(status, [&] { return Mesh(raw); }));
    }
    /** Vertices of the cut mesh (the originals first, then the seam copies). */
    std::size_t vertex_count() const noexcept { return weft_cut_vertex_count(handle_.get()); }
    std::size_t original_vertex_count() const noexcept { return weft_cut_original_vertex_count(handle_.get()); }
    /** Per cut vertex, its original vertex. */
    detail::ret<std::vector<std::uint32_t>> vertex_map() const {
        return detail::finish(detail::collect<std::uint32_t>(vertex_count(), 1, [&](std::uint32_t *out, std::size_t n) {
            return weft_cut_get_vertex_map(handle_.get(), out, n);
        }));
    }
    detail::ret<void> vertex_map(span<std::uint32_t> out) const {
        std::uint32_t one = 0;
        return detail::finish(detail::outcome(weft_cut_get_vertex_map(handle_.get(), detail::ptr(out, one), out.size())));
    }
    /** The number of seam pairs (cut edges). */
    std::size_t seam_pair_count() const noexcept { return weft_cut_seam_pair_count(handle_.get()); }
    /** The seam pairs, seam by seam in path order. */
    detail::ret<std::vector<CutSeamPair>> seam_pairs() const {
        result<std::vector<std::uint32_t>> flat = detail::collect<std::uint32_t>(
            seam_pair_count(), 6,
            [&](std::uint32_t *out, std::size_t n) { return weft_cut_get_seam_pairs(handle_.get(), out, n); });
        if (!flat) return detail::finish(result<std::vector<CutSeamPair>>(flat.status(), flat.message()));
        std::vector<CutSeamPair> out;
        out.reserve(flat->size() / 6);
        for (std::size_t k = 0; k + 6 <= flat->size(); k += 6) {
            const std::uint32_t *p = flat->data() + k;
            out.push_back(CutSeamPair{p[0], p[1], p[2], p[3], p[4], p[5]});
        }
        return detail::finish(result<std::vector<CutSeamPair>>(std::move(out)));
    }
    /** Writes the seam pairs into `out`, 6 values per pair (the fields of CutSeamPair). */
    detail::ret<void> seam_pairs(span<std::uint32_t> out) const {
        std::uint32_t one = 0;
        return detail::finish(
            detail::outcome(weft_cut_get_seam_pairs(handle_.get(), detail::ptr(out, one), out.size() / 6)));
    }
    /** The number of seams (user seams first, then automatic ones). */
    std::size_t seam_count() const noexcept { return weft_cut_seam_count(handle_.get()); }
    /** The seams: their ranges of seam pairs and whether the user gave them. */
    detail::ret<std::vector<CutSeam>> seams() const {
        const std::size_t n = seam_count();
        std::vector<std::size_t> ranges(2 * n);
        // A plain array: std::vector<bool> has no bool storage to write into.
        std::unique_ptr<bool[]> user(new bool[n + 1]);
        std::size_t one = 0;
        weft_status status =
            weft_cut_get_seams(handle_.get(), ranges.empty() ? &one : ranges.data(), user.get(), n);
        return detail::finish(detail::then<std::vector<CutSeam>>(status, [&] {
            std::vector<CutSeam> out;
            for (std::size_t k = 0; k < n; ++k) out.push_back(CutSeam{ranges[2 * k], ranges[2 * k + 1], user[k]});
            return out;
        }));
    }
    /** Per seam: the 3D length, the uv lengths of the left and right side, and left minus
     *  right, for a flattening `uv` of the cut mesh (2 doubles per cut vertex). */
    detail::ret<std::vector<CutSeamReport>> seam_report(span<const double> uv) const {
        if (uv.size() % 2 != 0) {
            return detail::finish(detail::refuse<std::vector<CutSeamReport>>("uv must hold 2 values per vertex"));
        }
        double in = 0.0;
        result<std::vector<double>> flat =
            detail::collect<double>(seam_count(), 4, [&](double *out, std::size_t n) {
                return weft_cut_seam_report(handle_.get(), detail::ptr(uv, in), uv.size() / 2, out, n);
            });
        if (!flat) return detail::finish(result<std::vector<CutSeamReport>>(flat.status(), flat.message()));
        std::vector<CutSeamReport> out;
        for (std::size_t k = 0; k + 4 <= flat->size(); k += 4) {
            const double *p = flat->data() + k;
            out.push_back(CutSeamReport{p[0], p[1], p[2], p[3]});
        }
        return detail::finish(result<std::vector<CutSeamReport>>(std::move(out)));
    }
    /** Writes the original mesh with the flattening `uv` of the cut mesh as per-corner
     *  texture coordinates to the OBJ file `path` (weft_cut_write_obj). */
    detail::ret<void> write_obj(span<const double> uv, const std::string &path) const {
        if (uv.size() % 2 != 0) {
            return detail::finish(detail::refuse<void>("uv must hold 2 values per vertex"));
        }
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_cut_write_obj(handle_.get(), detail::ptr(uv, one), uv.size() / 2, path.c_str())));
    }
    /** The C handle (owned by this object). */
    const weft_cut *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_cut, weft_cut_free>;
    explicit Cut(weft_cut *raw) : handle_(raw) {}
    static result<Cut> make_along(const Mesh &mesh, span<const std::uint32_t> seam_vertices,
                                  span<const std::size_t> seam_lengths, bool complete_to_disk) {
        std::uint32_t v = 0;
        std::size_t l = 0;
        weft_cut *raw = nullptr;
        weft_status status = weft_mesh_cut_along(mesh.get(), detail::ptr(seam_vertices, v),
                                                 detail::ptr(seam_lengths, l), seam_lengths.size(), complete_to_disk,
                                                 &raw);
        return detail::then<Cut>(status, [&] { return Cut(raw); });
    }
    Handle handle_;
};

/** Chebyshev deformation of a mesh with a uv (weft_deformer): handles, colliders, gravity. */
class Deformer {
public:
#if WEFT_HPP_EXCEPTIONS
    /** `mesh` with a uv per vertex (2 doubles each) defining the yarns. */
    Deformer(const Mesh &mesh, span<const double> uv,
             const weft_deformer_options &options = weft_deformer_options_default())
        : Deformer(make(mesh, uv, options).value()) {}
#endif
    /** As the constructor, for either error mode. */
    static detail::ret<Deformer> create(const Mesh &mesh, span<const double> uv,
                                        const weft_deformer_options &options = weft_deformer_options_default()) {
        return detail::finish(make(mesh, uv, options));
    }
    /** `mesh` with a uv per face corner (6 doubles per face: u v of corners 0, 1, 2), for a
     *  mesh cut open only in uv (weft_deformer_new_corner_uv). */
    static detail::ret<Deformer> from_corner_uv(const Mesh &mesh, span<const double> corner_uv,
                                                const weft_deformer_options &options = weft_deformer_options_default()) {
        if (corner_uv.size() % 6 != 0) {
            return detail::finish(detail::refuse<Deformer>("corner_uv must hold 6 values per face"));
        }
        double one = 0.0;
        weft_deformer *raw = nullptr;
        weft_status status = weft_deformer_new_corner_uv(mesh.get(), detail::ptr(corner_uv, one),
                                                         corner_uv.size() / 6, &options, &raw);
        return detail::finish(detail::then<Deformer>(status, [&] { return Deformer(raw); }));
    }
    /** Replaces the options. */
    detail::ret<void> set_options(const weft_deformer_options &options) {
        return detail::finish(detail::outcome(weft_deformer_set_options(handle_.get(), &options)));
    }
    /** Replaces the handles: vertices[i] is pinned to targets[3i .. 3i+3]. */
    detail::ret<void> set_handles(span<const std::uint32_t> vertices, span<const double> targets) {
        if (targets.size() != 3 * vertices.size()) {
            return detail::finish(detail::refuse<void>("targets must hold 3 values per handle vertex"));
        }
        return detail::finish(detail::outcome(
            weft_deformer_set_handles(handle_.get(), vertices.data(), targets.data(), vertices.size())));
    }
    /** Removes all handles. */
    detail::ret<void> clear_handles() {
        return detail::finish(detail::outcome(weft_deformer_set_handles(handle_.get(), nullptr, nullptr, 0)));
    }
    /** Moves the targets of existing handles (no refactorisation). */
    detail::ret<void> move_handles(span<const std::uint32_t> vertices, span<const double> targets) {
        if (targets.size() != 3 * vertices.size()) {
            return detail::finish(detail::refuse<void>("targets must hold 3 values per handle vertex"));
        }
        std::uint32_t v = 0;
        double t = 0.0;
        return detail::finish(detail::outcome(weft_deformer_move_handles(
            handle_.get(), detail::ptr(vertices, v), detail::ptr(targets, t), vertices.size())));
    }
    /** Adds a plane collider: the half-space behind the plane through `point` (3 doubles)
     *  with outward `normal` (3 doubles). */
    detail::ret<void> add_plane(span<const double> point, span<const double> normal) {
        if (point.size() != 3 || normal.size() != 3) {
            return detail::finish(detail::refuse<void>("point and normal must hold 3 values each"));
        }
        return detail::finish(detail::outcome(weft_deformer_add_plane(handle_.get(), point.data(), normal.data())));
    }
    /** Adds a sphere collider around `center` (3 doubles). */
    detail::ret<void> add_sphere(span<const double> center, double radius) {
        if (center.size() != 3) {
            return detail::finish(detail::refuse<void>("center must hold 3 values"));
        }
        return detail::finish(detail::outcome(weft_deformer_add_sphere(handle_.get(), center.data(), radius)));
    }
    /** Adds the inside of a closed mesh (copied) as a collider. */
    detail::ret<void> add_mesh_collider(const Mesh &mesh) {
        return detail::finish(detail::outcome(weft_deformer_add_mesh_collider(handle_.get(), mesh.get())));
    }
    /** Removes all colliders. */
    detail::ret<void> clear_colliders() {
        return detail::finish(detail::outcome(weft_deformer_clear_colliders(handle_.get())));
    }
    /** Up to `iterations` iterations (one time step each with dynamics). */
    detail::ret<weft_deform_report> step(std::uint32_t iterations) {
        weft_deform_report report{};
        weft_status status = weft_deformer_step(handle_.get(), iterations, &report);
        return detail::finish(detail::then<weft_deform_report>(status, [&] { return report; }));
    }
    /** Iterates until the stop rule holds or max_iterations. */
    detail::ret<weft_deform_report> deform() {
        weft_deform_report report{};
        weft_status status = weft_deformer_deform(handle_.get(), &report);
        return detail::finish(detail::then<weft_deform_report>(status, [&] { return report; }));
    }
    std::size_t vertex_count() const noexcept { return weft_deformer_vertex_count(handle_.get()); }
    std::size_t triangle_count() const noexcept { return weft_deformer_triangle_count(handle_.get()); }
    /** The current positions, 3 doubles per vertex. */
    detail::ret<std::vector<double>> positions() const {
        return detail::finish(detail::collect<double>(vertex_count(), 3, [&](double *out, std::size_t n) {
            return weft_deformer_get_positions(handle_.get(), out, n);
        }));
    }
    detail::ret<void> positions(span<double> out) const {
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_deformer_get_positions(handle_.get(), detail::ptr(out, one), out.size() / 3)));
    }
    /** Replaces the current positions (3 doubles per vertex) and zeroes the velocities. */
    detail::ret<void> set_positions(span<const double> positions) {
        if (positions.size() % 3 != 0) {
            return detail::finish(detail::refuse<void>("positions must hold 3 values per vertex"));
        }
        double one = 0.0;
        return detail::finish(detail::outcome(
            weft_deformer_set_positions(handle_.get(), detail::ptr(positions, one), positions.size() / 3)));
    }
    /** The yarn stretch of every face: 2 doubles (along u, along v; 1 = none). */
    detail::ret<std::vector<double>> face_stretch() const {
        return detail::finish(detail::collect<double>(triangle_count(), 2, [&](double *out, std::size_t n) {
            return weft_deformer_face_stretch(handle_.get(), out, n);
        }));
    }
    detail::ret<void> face_stretch(span<double> out) const {
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_deformer_face_stretch(handle_.get(), detail::ptr(out, one), out.size() / 2)));
    }
    /** The shear angle |90 deg - yarn angle| of every face of the current positions. */
    detail::ret<std::vector<double>> shear_angles() const {
        return detail::finish(detail::collect<double>(triangle_count(), 1, [&](double *out, std::size_t n) {
            return weft_deformer_shear_angles(handle_.get(), out, n);
        }));
    }
    detail::ret<void> shear_angles(span<double> out) const {
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_deformer_shear_angles(handle_.get(), detail::ptr(out, one), out.size())));
    }
    /** The C handle (owned by this object). */
    weft_deformer *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_deformer, weft_deformer_free>;
    explicit Deformer(weft_deformer *raw) : handle_(raw) {}
    static result<Deformer> make(const Mesh &mesh, span<const double> uv, const weft_deformer_options &options) {
        if (uv.size() % 2 != 0) {
            return detail::refuse<Deformer>("uv must hold 2 values per vertex");
        }
        double one = 0.0;
        weft_deformer *raw = nullptr;
        weft_status status = weft_deformer_new(mesh.get(), detail::ptr(uv, one), uv.size() / 2, &options, &raw);
        return detail::then<Deformer>(status, [&] { return Deformer(raw); });
    }
    Handle handle_;
};

/** Isolines of a flattening (weft_polylines): polylines on the surface with their points
 *  in uv and 3D, axis (WEFT_AXIS_U or WEFT_AXIS_V), level and an open/closed flag. */
class Isolines {
public:
    /** The isolines of `axis` (WEFT_AXIS_U, WEFT_AXIS_V or WEFT_AXIS_BOTH) at the levels
     *  k * spacing + offset of `uv` (2 doubles per vertex of `mesh`). */
    static detail::ret<Isolines> from_uv(const Mesh &mesh, span<const double> uv, std::uint32_t axis, double spacing,
                                         double offset = 0.0) {
        if (uv.size() % 2 != 0) {
            return detail::finish(detail::refuse<Isolines>("uv must hold 2 values per vertex"));
        }
        double one = 0.0;
        weft_polylines *raw = nullptr;
        weft_status status =
            weft_isolines_from_uv(mesh.get(), detail::ptr(uv, one), uv.size() / 2, axis, spacing, offset, &raw);
        return detail::finish(detail::then<Isolines>(status, [&] { return Isolines(raw); }));
    }
    /** As from_uv with the mesh and the current uv of `solver`. */
    static detail::ret<Isolines> from_solver(const Solver &solver, std::uint32_t axis, double spacing,
                                             double offset = 0.0) {
        weft_polylines *raw = nullptr;
        weft_status status = weft_isolines_from_solver(solver.get(), axis, spacing, offset, &raw);
        return detail::finish(detail::then<Isolines>(status, [&] { return Isolines(raw); }));
    }
    /** The number of polylines. */
    std::size_t count() const noexcept { return weft_polylines_count(handle_.get()); }
    /** The number of points of polyline `index` (0 out of range). */
    std::size_t point_count(std::size_t index) const noexcept {
        return weft_polylines_point_count(handle_.get(), index);
    }
    /** The same as point_count() (the name of 0.1.0). */
    std::size_t length(std::size_t index) const noexcept { return point_count(index); }
    /** Whether polyline `index` is a loop (its last point connects to its first). */
    bool is_closed(std::size_t index) const noexcept { return weft_polylines_is_closed(handle_.get(), index); }
    /** WEFT_AXIS_U or WEFT_AXIS_V (WEFT_AXIS_BOTH out of range). */
    std::uint32_t axis(std::size_t index) const noexcept { return weft_polylines_axis(handle_.get(), index); }
    /** The constant u or v of polyline `index` (NaN out of range). */
    double level(std::size_t index) const noexcept { return weft_polylines_level(handle_.get(), index); }
    /** The uv points of polyline `index`, 2 doubles each; fails for an index out of range. */
    detail::ret<std::vector<double>> points_uv(std::size_t index) const {
        return detail::finish(detail::collect<double>(point_count(index), 2, [&](double *out, std::size_t n) {
            return weft_polylines_points_uv(handle_.get(), index, out, n);
        }));
    }
    detail::ret<void> points_uv(std::size_t index, span<double> out) const {
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_polylines_points_uv(handle_.get(), index, detail::ptr(out, one), out.size() / 2)));
    }
    /** The 3D points of polyline `index`, 3 doubles each; fails for an index out of range. */
    detail::ret<std::vector<double>> points_3d(std::size_t index) const {
        return detail::finish(detail::collect<double>(point_count(index), 3, [&](double *out, std::size_t n) {
            return weft_polylines_points_3d(handle_.get(), index, out, n);
        }));
    }
    detail::ret<void> points_3d(std::size_t index, span<double> out) const {
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_polylines_points_3d(handle_.get(), index, detail::ptr(out, one), out.size() / 3)));
    }
    /** The C handle (owned by this object). */
    const weft_polylines *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_polylines, weft_polylines_free>;
    explicit Isolines(weft_polylines *raw) : handle_(raw) {}
    Handle handle_;
};

/** A Chebyshev net (weft_net): nodes where u = i h + offset_u and v = j h + offset_v, and
 *  edges between neighbouring nodes along each isoline. */
class Net {
public:
    /** The net of `uv` (2 doubles per vertex of `mesh`) at spacing `spacing`. */
    static detail::ret<Net> from_uv(const Mesh &mesh, span<const double> uv, double spacing, double offset_u = 0.0,
                                    double offset_v = 0.0) {
        if (uv.size() % 2 != 0) {
            return detail::finish(detail::refuse<Net>("uv must hold 2 values per vertex"));
        }
        double one = 0.0;
        weft_net *raw = nullptr;
        weft_status status =
            weft_net_from_uv(mesh.get(), detail::ptr(uv, one), uv.size() / 2, spacing, offset_u, offset_v, &raw);
        return detail::finish(detail::then<Net>(status, [&] { return Net(raw); }));
    }
    /** As from_uv with the mesh and the current uv of `solver`. */
    static detail::ret<Net> from_solver(const Solver &solver, double spacing, double offset_u = 0.0,
                                        double offset_v = 0.0) {
        weft_net *raw = nullptr;
        weft_status status = weft_net_from_solver(solver.get(), spacing, offset_u, offset_v, &raw);
        return detail::finish(detail::then<Net>(status, [&] { return Net(raw); }));
    }
    std::size_t node_count() const noexcept { return weft_net_node_count(handle_.get()); }
    std::size_t edge_count() const noexcept { return weft_net_edge_count(handle_.get()); }
    /** Node positions in 3D, 3 doubles each. */
    detail::ret<std::vector<double>> nodes_3d() const {
        return detail::finish(detail::collect<double>(node_count(), 3, [&](double *out, std::size_t n) {
            return weft_net_nodes_3d(handle_.get(), out, n);
        }));
    }
    detail::ret<void> nodes_3d(span<double> out) const {
        double one = 0.0;
        return detail::finish(detail::outcome(weft_net_nodes_3d(handle_.get(), detail::ptr(out, one), out.size() / 3)));
    }
    /** Node positions in uv, 2 doubles each. */
    detail::ret<std::vector<double>> nodes_uv() const {
        return detail::finish(detail::collect<double>(node_count(), 2, [&](double *out, std::size_t n) {
            return weft_net_nodes_uv(handle_.get(), out, n);
        }));
    }
    detail::ret<void> nodes_uv(span<double> out) const {
        double one = 0.0;
        return detail::finish(detail::outcome(weft_net_nodes_uv(handle_.get(), detail::ptr(out, one), out.size() / 2)));
    }
    /** Node labels (i, j), 2 int64 each. */
    detail::ret<std::vector<std::int64_t>> node_labels() const {
        return detail::finish(detail::collect<std::int64_t>(node_count(), 2, [&](std::int64_t *out, std::size_t n) {
            return weft_net_node_labels(handle_.get(), out, n);
        }));
    }
    detail::ret<void> node_labels(span<std::int64_t> out) const {
        std::int64_t one = 0;
        return detail::finish(
            detail::outcome(weft_net_node_labels(handle_.get(), detail::ptr(out, one), out.size() / 2)));
    }
    /** Edges, 2 node indices each. */
    detail::ret<std::vector<std::uint32_t>> edges() const {
        return detail::finish(detail::collect<std::uint32_t>(edge_count(), 2, [&](std::uint32_t *out, std::size_t n) {
            return weft_net_edges(handle_.get(), out, n);
        }));
    }
    detail::ret<void> edges(span<std::uint32_t> out) const {
        std::uint32_t one = 0;
        return detail::finish(detail::outcome(weft_net_edges(handle_.get(), detail::ptr(out, one), out.size() / 2)));
    }
    /** The C handle (owned by this object). */
    const weft_net *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_net, weft_net_free>;
    explicit Net(weft_net *raw) : handle_(raw) {}
    Handle handle_;
};

/** Several pieces flattened together with seams of equal length (weft_garment_*). */
class Garment {
public:
    /** An empty garment (fails only for lack of memory: throws, or aborts without
     *  exceptions). */
    Garment() {
        weft_garment *raw = nullptr;
        detail::constructed(weft_garment_new(&raw));
        handle_ = Handle(raw);
    }
    /** As the constructor, with the failure as a result. */
    static detail::ret<Garment> create() {
        weft_garment *raw = nullptr;
        weft_status status = weft_garment_new(&raw);
        return detail::finish(detail::then<Garment>(status, [&] { return Garment(raw); }));
    }
    Garment(Garment &&) noexcept = default;
    Garment &operator=(Garment &&) noexcept = default;

    /** Adds a copy of `mesh` called `name` with the grain `grain` (3 doubles; nullptr for
     *  none) through `grain_vertex` (negative: the vertex nearest the area centroid);
     *  returns the piece's index. */
    detail::ret<std::size_t> add_piece(const std::string &name, const Mesh &mesh, const double *grain = nullptr,
                                       std::int64_t grain_vertex = -1) {
        return detail::finish(make_piece(name, mesh, grain, grain_vertex));
    }
    /** As above with the grain as 3 values (std::array, a braced list, ...). */
    detail::ret<std::size_t> add_piece(const std::string &name, const Mesh &mesh, span<const double> grain,
                                       std::int64_t grain_vertex = -1) {
        if (grain.size() != 3) {
            return detail::finish(detail::refuse<std::size_t>("grain must hold 3 values"));
        }
        return detail::finish(make_piece(name, mesh, grain.data(), grain_vertex));
    }
    /** Sews the vertex path `a` of piece `piece_a` to `b` of `piece_b` (a[0] meets b[0]);
     *  returns the seam's index. */
    detail::ret<std::size_t> add_seam(std::size_t piece_a, span<const std::uint32_t> a, std::size_t piece_b,
                                      span<const std::uint32_t> b, bool match_points = false) {
        std::size_t index = 0;
        std::uint32_t one_a = 0, one_b = 0;
        weft_status status = weft_garment_add_seam(handle_.get(), piece_a, detail::ptr(a, one_a), a.size(), piece_b,
                                                   detail::ptr(b, one_b), b.size(), match_points ? 1 : 0, &index);
        return detail::finish(detail::then<std::size_t>(status, [&] { return index; }));
    }
    /** Shrinkage [warp_pct, weft_pct] of one piece, or of the whole garment by default. */
    detail::ret<void> set_shrinkage(double warp_pct, double weft_pct, std::size_t piece = SIZE_MAX) {
        return detail::finish(detail::outcome(weft_garment_set_shrinkage(handle_.get(), piece, warp_pct, weft_pct)));
    }
    /** Validates and flattens all pieces jointly; a failure names the seam, the piece and
     *  the vertex at fault. */
    detail::ret<void> solve() { return detail::finish(detail::outcome(weft_garment_solve(handle_.get()))); }
    /** Validates and flattens all pieces jointly with `options` (start from
     *  garment_options_default()); returns what the solve did. A bad option fails naming
     *  the field (`options.seam_weight: ...`) and leaves the garment unsolved. */
    detail::ret<weft_garment_report> solve(const weft_garment_options &options) {
        weft_garment_report out{};
        weft_status status = weft_garment_solve_with(handle_.get(), &options, &out);
        return detail::finish(detail::then<weft_garment_report>(status, [&] { return out; }));
    }
    std::size_t piece_count() const noexcept { return weft_garment_piece_count(handle_.get()); }
    std::size_t seam_count() const noexcept { return weft_garment_seam_count(handle_.get()); }
    /** The vertex count of `piece` (the rows uv(piece) holds; 0 out of range). */
    std::size_t piece_vertex_count(std::size_t piece) const noexcept {
        return weft_garment_piece_vertex_count(handle_.get(), piece);
    }
    /** The cut uv of `piece`, 2 doubles per vertex; fails before solve() or for a piece
     *  out of range. */
    detail::ret<std::vector<double>> uv(std::size_t piece) const {
        // A piece out of range counts 0 rows; the library then names the piece.
        return detail::finish(detail::collect<double>(piece_vertex_count(piece), 2, [&](double *p, std::size_t n) {
            return weft_garment_get_uv(handle_.get(), piece, p, n);
        }));
    }
    /** Writes the cut uv of `piece` into `out` (2 doubles per vertex). */
    detail::ret<void> uv(std::size_t piece, span<double> out) const {
        double one = 0.0;
        return detail::finish(
            detail::outcome(weft_garment_get_uv(handle_.get(), piece, detail::ptr(out, one), out.size() / 2)));
    }
    /** The report of seam `seam`; fails before solve() or for a seam out of range. */
    detail::ret<weft_seam_report> seam_report(std::size_t seam) const {
        weft_seam_report out{};
        weft_status status = weft_garment_seam_report(handle_.get(), seam, &out);
        return detail::finish(detail::then<weft_seam_report>(status, [&] { return out; }));
    }
    /** Every seam's report, in the order the seams were added. */
    detail::ret<std::vector<weft_seam_report>> seam_report() const {
        std::vector<weft_seam_report> out;
        const std::size_t n = seam_count();
        for (std::size_t k = 0; k < n; ++k) {
            weft_seam_report r{};
            weft_status status = weft_garment_seam_report(handle_.get(), k, &r);
            if (status != WEFT_OK) {
                return detail::finish(result<std::vector<weft_seam_report>>(status, weft_last_error_message()));
            }
            out.push_back(r);
        }
        return detail::finish(result<std::vector<weft_seam_report>>(std::move(out)));
    }
    /** The report of piece `piece` (its error, shear, flips, overlaps and grain against its
     *  own separate flattening's); fails before solve() or for a piece out of range. */
    detail::ret<weft_piece_report> piece_report(std::size_t piece) const {
        weft_piece_report out{};
        weft_status status = weft_garment_piece_report(handle_.get(), piece, &out);
        return detail::finish(detail::then<weft_piece_report>(status, [&] { return out; }));
    }
    /** Every piece's report, in the order the pieces were added. */
    detail::ret<std::vector<weft_piece_report>> piece_report() const {
        std::vector<weft_piece_report> out;
        const std::size_t n = piece_count();
        for (std::size_t k = 0; k < n; ++k) {
            weft_piece_report r{};
            weft_status status = weft_garment_piece_report(handle_.get(), k, &r);
            if (status != WEFT_OK) {
                return detail::finish(result<std::vector<weft_piece_report>>(status, weft_last_error_message()));
            }
            out.push_back(r);
        }
        return detail::finish(result<std::vector<weft_piece_report>>(std::move(out)));
    }
    /** The C handle (owned by this object). */
    weft_garment *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_garment, weft_garment_free>;
    explicit Garment(weft_garment *raw) : handle_(raw) {}
    result<std::size_t> make_piece(const std::string &name, const Mesh &mesh, const double *grain,
                                   std::int64_t grain_vertex) {
        std::size_t index = 0;
        weft_status status = weft_garment_add_piece(handle_.get(), name.c_str(), mesh.get(), grain, grain_vertex, &index);
        return detail::then<std::size_t>(status, [&] { return index; });
    }
    Handle handle_;
};

// ---- pattern export ----

/** The options of the pattern writers (weft_export_options; the name is kept as a string). */
struct ExportOptions {
    weft_export_options c = weft_export_options_default();
    std::string name = "PIECE";
    /** The C struct with `name` pointing into this object (valid while it lives). */
    weft_export_options get() const {
        weft_export_options o = c;
        o.name = name.c_str();
        return o;
    }
};

namespace detail {
/** The text a weft_export_*_to_buffer call writes (`fill(buffer, capacity)`), sized by its
 *  _count function (`count(&bytes)`, the NUL included); the writer runs for each. */
template <typename Count, typename Fill>
result<std::string> export_text(Count count, Fill fill) {
    std::size_t bytes = 0;
    weft_status status = count(&bytes);
    if (status != WEFT_OK) return result<std::string>(status, weft_last_error_message());
    std::string text(bytes, '\0');
    status = fill(&text[0], bytes);
    if (status != WEFT_OK) return result<std::string>(status, weft_last_error_message());
    text.resize(bytes - 1); // without the NUL
    return result<std::string>(std::move(text));
}

/** An outline / seam-allowance array of `width` values per row, sized by its _count
 *  function. */
template <typename T, typename Count, typename Fill>
result<std::vector<T>> export_rows(std::size_t width, Count count, Fill fill) {
    std::size_t rows = 0;
    weft_status status = count(&rows);
    if (status != WEFT_OK) return result<std::vector<T>>(status, weft_last_error_message());
    return collect<T>(rows, width, fill);
}
} // namespace detail

/** The pattern of a solver's current uv, or of a mesh and a uv array (2 doubles per
 *  vertex): SVG, DXF and OBJ as strings or files (written atomically), the outline, the
 *  seam allowance and the boundary report. Every fallible call throws weft::Error, or
 *  returns a weft::result without exceptions. The solver or mesh is not copied: it must
 *  outlive the Pattern. */
class Pattern {
public:
    explicit Pattern(const Solver &solver) : solver_(solver.get()) {}
#if WEFT_HPP_EXCEPTIONS
    Pattern(const Mesh &mesh, std::vector<double> uv) : Pattern(make(mesh, std::move(uv)).value()) {}
#endif
    /** As the constructor from a mesh and a uv array, for either error mode. */
    static detail::ret<Pattern> create(const Mesh &mesh, std::vector<double> uv) {
        return detail::finish(make(mesh, std::move(uv)));
    }

    detail::ret<std::string> svg(const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        return detail::finish(detail::export_text(
            [&](std::size_t *n) {
                return solver_ ? weft_export_svg_count(solver_, &o, n)
                               : weft_export_svg_uv_count(mesh_, uv_.data(), rows(), &o, n);
            },
            [&](char *b, std::size_t c) {
                return solver_ ? weft_export_svg_to_buffer(solver_, &o, b, c)
                               : weft_export_svg_uv_to_buffer(mesh_, uv_.data(), rows(), &o, b, c);
            }));
    }
    detail::ret<std::string> dxf(const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        return detail::finish(detail::export_text(
            [&](std::size_t *n) {
                return solver_ ? weft_export_dxf_count(solver_, &o, n)
                               : weft_export_dxf_uv_count(mesh_, uv_.data(), rows(), &o, n);
            },
            [&](char *b, std::size_t c) {
                return solver_ ? weft_export_dxf_to_buffer(solver_, &o, b, c)
                               : weft_export_dxf_uv_to_buffer(mesh_, uv_.data(), rows(), &o, b, c);
            }));
    }
    detail::ret<std::string> obj() const {
        return detail::finish(detail::export_text(
            [&](std::size_t *n) {
                return solver_ ? weft_export_obj_count(solver_, n)
                               : weft_export_obj_uv_count(mesh_, uv_.data(), rows(), n);
            },
            [&](char *b, std::size_t c) {
                return solver_ ? weft_export_obj_to_buffer(solver_, b, c)
                               : weft_export_obj_uv_to_buffer(mesh_, uv_.data(), rows(), b, c);
            }));
    }
    detail::ret<void> write_svg(const std::string &path, const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        return detail::check(solver_ ? weft_export_svg(solver_, &o, path.c_str())
                                     : weft_export_svg_uv(mesh_, uv_.data(), rows(), &o, path.c_str()));
    }
    detail::ret<void> write_dxf(const std::string &path, const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        return detail::check(solver_ ? weft_export_dxf(solver_, &o, path.c_str())
                                     : weft_export_dxf_uv(mesh_, uv_.data(), rows(), &o, path.c_str()));
    }
    detail::ret<void> write_obj(const std::string &path) const {
        return detail::check(solver_ ? weft_export_obj(solver_, path.c_str())
                                     : weft_export_obj_uv(mesh_, uv_.data(), rows(), path.c_str()));
    }
    /** The boundary loop's vertices, counter-clockwise in uv. */
    detail::ret<std::vector<std::uint32_t>> outline_vertices() const {
        return detail::finish(detail::export_rows<std::uint32_t>(
            1, [&](std::size_t *n) { return outline_count(n); },
            [&](std::uint32_t *v, std::size_t c) {
                return solver_ ? weft_outline(solver_, v, nullptr, c)
                               : weft_outline_uv(mesh_, uv_.data(), rows(), v, nullptr, c);
            }));
    }
    /** The boundary loop's uv points, 2 doubles per point. */
    detail::ret<std::vector<double>> outline_uv() const {
        return detail::finish(detail::export_rows<double>(
            2, [&](std::size_t *n) { return outline_count(n); },
            [&](double *p, std::size_t c) {
                return solver_ ? weft_outline(solver_, nullptr, p, c)
                               : weft_outline_uv(mesh_, uv_.data(), rows(), nullptr, p, c);
            }));
    }
    /** The seam-allowance offset, rows (x, y, bulge); max_angle_deg > 0 splits the arcs. */
    detail::ret<std::vector<double>> seam_allowance(double distance, double max_angle_deg = 0.0) const {
        return detail::finish(detail::export_rows<double>(
            3,
            [&](std::size_t *n) {
                return solver_ ? weft_seam_allowance_count(solver_, distance, max_angle_deg, n)
                               : weft_seam_allowance_uv_count(mesh_, uv_.data(), rows(), distance, max_angle_deg, n);
            },
            [&](double *p, std::size_t c) {
                return solver_ ? weft_seam_allowance(solver_, distance, max_angle_deg, p, c)
                               : weft_seam_allowance_uv(mesh_, uv_.data(), rows(), distance, max_angle_deg, p, c);
            }));
    }
    /** The boundary stretch from `from` to `to` along the outline (3D and uv lengths). */
    detail::ret<weft_boundary_segment_report> boundary_segment(std::uint32_t from, std::uint32_t to) const {
        weft_boundary_segment_report out{};
        weft_status status = solver_ ? weft_boundary_segment(solver_, from, to, &out)
                                     : weft_boundary_segment_uv(mesh_, uv_.data(), rows(), from, to, &out);
        return detail::finish(detail::then<weft_boundary_segment_report>(status, [&] { return out; }));
    }

private:
    Pattern(const weft_mesh *mesh, std::vector<double> uv) : mesh_(mesh), uv_(std::move(uv)) {}
    static result<Pattern> make(const Mesh &mesh, std::vector<double> uv) {
        if (uv.size() % 2 != 0) return detail::refuse<Pattern>("uv must hold 2 values per vertex");
        return result<Pattern>(Pattern(mesh.get(), std::move(uv)));
    }
    weft_status outline_count(std::size_t *n) const {
        return solver_ ? weft_outline_count(solver_, n) : weft_outline_uv_count(mesh_, uv_.data(), rows(), n);
    }
    std::size_t rows() const noexcept { return uv_.size() / 2; }
    const weft_solver *solver_ = nullptr;
    const weft_mesh *mesh_ = nullptr;
    std::vector<double> uv_;
};

} // namespace weft

#undef WEFT_HPP_NODISCARD

#endif // WEFT_HPP
