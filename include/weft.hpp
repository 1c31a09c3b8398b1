/**
 * @file weft.hpp
 * @brief Header-only C++17 RAII wrapper over the weft C API (weft.h).
 *
 * weft::Mesh, weft::Constraints and weft::Solver own their C handle (move-only; the
 * destructor frees it). Every failing call throws weft::Error, which carries the
 * ::weft_status and the message of weft_last_error_message(). A progress callback is a
 * std::function; an exception it throws cancels the solve and is rethrown from
 * Solver::step / Solver::flatten (it never unwinds through the C library).
 * Thread safety is that of weft.h: one object is used by one thread at a time, distinct
 * objects are independent, const member functions only read.
 */
#ifndef WEFT_HPP
#define WEFT_HPP

#include "weft.h"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

namespace detail {
/** Throws weft::Error unless status is WEFT_OK. */
inline void check(weft_status status) {
    if (status != WEFT_OK) {
        throw Error(status, weft_last_error_message());
    }
}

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
} // namespace detail

/** The library version string, e.g. "0.1.0". */
inline std::string version() { return weft_version(); }

/** Sets the number of threads weft computes with in this process (0 = automatic, 1 = the
 *  calling thread only, no pool); see weft_set_threads. Throws weft::Error above 4096. */
inline void set_threads(std::size_t threads) { detail::check(weft_set_threads(threads)); }

/** The number of threads the next call computes with (never 0). */
inline std::size_t threads() { return weft_threads(); }

/** An immutable triangle mesh. */
class Mesh {
public:
    /** From flat arrays: positions 3 doubles per vertex, triangles 3 indices per face. */
    Mesh(const std::vector<double> &positions, const std::vector<std::uint32_t> &triangles) {
        if (positions.size() % 3 != 0 || triangles.size() % 3 != 0) {
            throw Error(WEFT_ERR_INVALID_ARGUMENT, "positions and triangles must hold whole rows of 3");
        }
        weft_mesh *raw = nullptr;
        detail::check(weft_mesh_new(positions.data(), positions.size() / 3, triangles.data(), triangles.size() / 3, &raw));
        handle_ = Handle(raw);
    }
    /** Reads an OBJ or OFF file (by extension). */
    static Mesh from_file(const std::string &path) {
        weft_mesh *raw = nullptr;
        detail::check(weft_mesh_from_file(path.c_str(), &raw));
        return Mesh(raw);
    }
    std::size_t vertex_count() const noexcept { return weft_mesh_vertex_count(handle_.get()); }
    std::size_t triangle_count() const noexcept { return weft_mesh_triangle_count(handle_.get()); }
    /** Throws the first problem that prevents flattening (not a disk, degenerate, ...). */
    void validate() const { detail::check(weft_mesh_validate(handle_.get())); }
    /** Positions, 3 doubles per vertex. */
    std::vector<double> positions() const {
        std::vector<double> out(3 * vertex_count());
        detail::check(weft_mesh_get_positions(handle_.get(), out.data(), vertex_count()));
        return out;
    }
    /** Triangles, 3 indices per face. */
    std::vector<std::uint32_t> triangles() const {
        std::vector<std::uint32_t> out(3 * triangle_count());
        detail::check(weft_mesh_get_triangles(handle_.get(), out.data(), triangle_count()));
        return out;
    }
    /** The C handle (owned by this object). */
    const weft_mesh *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_mesh, weft_mesh_free>;
    explicit Mesh(weft_mesh *raw) : handle_(raw) {}
    Handle handle_;
};

/** Pins and yarn lines. */
class Constraints {
public:
    Constraints() {
        weft_constraints *raw = nullptr;
        detail::check(weft_constraints_new(&raw));
        handle_ = Handle(raw);
    }
    /** Pins vertex at (u, v). */
    Constraints &pin_uv(std::uint32_t vertex, double u, double v) {
        detail::check(weft_constraints_pin_uv(handle_.get(), vertex, u, v));
        return *this;
    }
    /** The vertices share one u coordinate. */
    Constraints &same_u(const std::vector<std::uint32_t> &vertices) {
        detail::check(weft_constraints_same_u(handle_.get(), vertices.data(), vertices.size()));
        return *this;
    }
    /** The vertices share one v coordinate. */
    Constraints &same_v(const std::vector<std::uint32_t> &vertices) {
        detail::check(weft_constraints_same_v(handle_.get(), vertices.data(), vertices.size()));
        return *this;
    }
    /** The warp through `vertex` (-1: the vertex nearest the area centroid) runs along
     *  (x, y, z) projected onto the surface, u increasing along it. */
    Constraints &set_grain(double x, double y, double z, std::int64_t vertex = -1) {
        detail::check(weft_constraints_set_grain(handle_.get(), x, y, z, vertex));
        return *this;
    }
    /** The vertices (an edge path) are one warp yarn. */
    Constraints &set_grain_curve(const std::vector<std::uint32_t> &vertices) {
        detail::check(weft_constraints_set_grain_curve(handle_.get(), vertices.data(), vertices.size()));
        return *this;
    }
    Constraints &clear_grain() {
        detail::check(weft_constraints_clear_grain(handle_.get()));
        return *this;
    }
    /** The C handle (owned by this object). */
    const weft_constraints *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_constraints, weft_constraints_free>;
    Handle handle_;
};

/** Progress callback: (iteration, objective) -> true to continue, false to cancel. */
using Progress = std::function<bool(std::uint32_t, double)>;

/** A flattening in progress. */
class Solver {
public:
    /** Options start from weft_solver_options_default(); their progress fields are ignored
     *  (use set_progress). */
    explicit Solver(const Mesh &mesh, const Constraints *constraints = nullptr,
                    weft_solver_options options = weft_solver_options_default()) {
        options.progress = nullptr;
        options.user_data = nullptr;
        weft_solver *raw = nullptr;
        detail::check(weft_solver_new(mesh.get(), constraints ? constraints->get() : nullptr, &options, &raw));
        handle_ = Handle(raw);
    }
    Solver(const Mesh &mesh, const Constraints &constraints,
           weft_solver_options options = weft_solver_options_default())
        : Solver(mesh, &constraints, options) {}
    Solver(Solver &&) noexcept = default;
    Solver &operator=(Solver &&) noexcept = default;

    /** Sets (or, with an empty function, removes) the progress callback. */
    void set_progress(Progress progress) { progress_ = std::move(progress); }
    /** The stop rule of the following step() / flatten() calls (default
     *  WEFT_STOP_RULE_QUALITY; WEFT_STOP_RULE_MOTION is the paper's rule). */
    void set_stop_rule(weft_stop_rule rule) {
        detail::check(weft_solver_set_stop_rule(handle_.get(), rule));
    }
    /** Switches the injectivity safeguards (on by default; false = the paper's
     *  unconstrained iterations, which may fold); see weft_solver_set_injective. */
    void set_injective(bool injective) {
        detail::check(weft_solver_set_injective(handle_.get(), injective));
    }
    void init_lscm() { detail::check(weft_solver_init_lscm(handle_.get())); }
    /** Starts from the net draped along the grain; throws without a grain. */
    void init_drape() { detail::check(weft_solver_init_drape(handle_.get())); }
    /** Warm start: 2 doubles per vertex. */
    void set_uv(const std::vector<double> &uv) {
        if (uv.size() % 2 != 0) {
            throw Error(WEFT_ERR_INVALID_ARGUMENT, "uv must hold 2 values per vertex");
        }
        detail::check(weft_solver_set_uv(handle_.get(), uv.data(), uv.size() / 2));
    }
    /** Up to `iterations` iterations; throws weft::Error (WEFT_ERR_CANCELLED when the
     *  callback returned false) or rethrows the callback's exception. */
    weft_report step(std::uint32_t iterations) {
        return run([&](weft_report *r) { return weft_solver_step(handle_.get(), iterations, r); });
    }
    /** Iterates until converged or max_iterations. */
    weft_report flatten() {
        return run([&](weft_report *r) { return weft_solver_flatten(handle_.get(), r); });
    }
    std::size_t vertex_count() const noexcept { return weft_solver_vertex_count(handle_.get()); }
    std::size_t triangle_count() const noexcept { return weft_solver_triangle_count(handle_.get()); }
    std::uint32_t iterations() const noexcept { return weft_solver_iterations(handle_.get()); }
    /** The current uv, 2 doubles per vertex; throws before the first start (no uv yet). */
    std::vector<double> uv() const {
        std::vector<double> out(2 * vertex_count());
        detail::check(weft_solver_get_uv(handle_.get(), out.data(), vertex_count()));
        return out;
    }
    weft_error_summary error() const {
        weft_error_summary out{};
        detail::check(weft_solver_error(handle_.get(), &out));
        return out;
    }
    /** Pairs of outline edges of the current uv that cross or touch (the piece overlaps
     *  itself); throws before the first start (no uv yet). */
    std::uint32_t overlaps() const {
        std::uint32_t out = 0;
        detail::check(weft_solver_overlaps(handle_.get(), &out));
        return out;
    }
    /** Where the warp runs against the grain; throws without a grain or before a start. */
    weft_grain_report grain() const {
        weft_grain_report out{};
        detail::check(weft_solver_grain(handle_.get(), &out));
        return out;
    }
    std::vector<double> face_errors() const {
        std::vector<double> out(triangle_count());
        detail::check(weft_solver_face_errors(handle_.get(), out.data(), out.size()));
        return out;
    }
    std::vector<double> shear_angles() const {
        std::vector<double> out(triangle_count());
        detail::check(weft_solver_shear_angles(handle_.get(), out.data(), out.size()));
        return out;
    }
    std::vector<weft_face_metrics> face_metrics() const {
        std::vector<weft_face_metrics> out(triangle_count());
        detail::check(weft_solver_face_metrics(handle_.get(), out.data(), out.size()));
        return out;
    }
    std::vector<double> objective_history() const {
        std::vector<double> out(weft_solver_objective_history_length(handle_.get()));
        detail::check(weft_solver_objective_history(handle_.get(), out.empty() ? nullptr : out.data(), out.size()));
        return out;
    }
    /** The C handle (owned by this object). */
    weft_solver *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_solver, weft_solver_free>;

    struct Trampoline {
        const Progress *progress;
        std::exception_ptr exception;
        static int call(std::uint32_t iteration, double objective, void *user_data) noexcept {
            auto *self = static_cast<Trampoline *>(user_data);
            try {
                return (*self->progress)(iteration, objective) ? 0 : 1;
            } catch (...) {
                self->exception = std::current_exception();
                return 1;
            }
        }
    };

    template <typename Call>
    weft_report run(Call call) {
        Trampoline trampoline{&progress_, nullptr};
        if (progress_) {
            detail::check(weft_solver_set_progress(handle_.get(), &Trampoline::call, &trampoline));
        }
        weft_report report{};
        weft_status status = call(&report);
        if (progress_) {
            weft_solver_set_progress(handle_.get(), nullptr, nullptr);
        }
        if (trampoline.exception) {
            std::rethrow_exception(trampoline.exception);
        }
        detail::check(status);
        return report;
    }

    Handle handle_;
    Progress progress_;
};

/** Several pieces flattened together with seams of equal length (weft_garment_*). */
class Garment {
public:
    Garment() {
        weft_garment *raw = nullptr;
        detail::check(weft_garment_new(&raw));
        handle_ = Handle(raw);
    }
    Garment(Garment &&) noexcept = default;
    Garment &operator=(Garment &&) noexcept = default;

    /** Adds a copy of `mesh` called `name` with the grain `grain` (3 doubles; nullptr for
     *  none) through `grain_vertex` (negative: the vertex nearest the area centroid);
     *  returns the piece's index. */
    std::size_t add_piece(const std::string &name, const Mesh &mesh, const double *grain = nullptr,
                          std::int64_t grain_vertex = -1) {
        std::size_t index = 0;
        detail::check(weft_garment_add_piece(handle_.get(), name.c_str(), mesh.get(), grain, grain_vertex, &index));
        vertex_counts_.push_back(mesh.vertex_count());
        return index;
    }
    /** Sews the vertex path `a` of piece `piece_a` to `b` of `piece_b` (a[0] meets b[0]);
     *  returns the seam's index. */
    std::size_t add_seam(std::size_t piece_a, const std::vector<std::uint32_t> &a, std::size_t piece_b,
                         const std::vector<std::uint32_t> &b, bool match_points = false) {
        std::size_t index = 0;
        detail::check(weft_garment_add_seam(handle_.get(), piece_a, a.data(), a.size(), piece_b, b.data(), b.size(),
                                            match_points ? 1 : 0, &index));
        seam_count_ = index + 1;
        return index;
    }
    /** Shrinkage [warp_pct, weft_pct] of one piece, or of the whole garment by default. */
    void set_shrinkage(double warp_pct, double weft_pct, std::size_t piece = SIZE_MAX) {
        detail::check(weft_garment_set_shrinkage(handle_.get(), piece, warp_pct, weft_pct));
    }
    /** Validates and flattens all pieces jointly; throws weft::Error naming the seam, the
     *  piece and the vertex at fault. */
    void solve() { detail::check(weft_garment_solve(handle_.get())); }
    std::size_t piece_count() const noexcept { return vertex_counts_.size(); }
    std::size_t seam_count() const noexcept { return seam_count_; }
    /** The cut uv of `piece`, 2 doubles per vertex; throws before solve() or for a piece
     *  out of range. */
    std::vector<double> uv(std::size_t piece) const {
        // A piece out of range gets a one-vertex buffer, so that the library names the piece.
        std::size_t n = piece < vertex_counts_.size() ? vertex_counts_[piece] : 1;
        std::vector<double> out(2 * n);
        detail::check(weft_garment_get_uv(handle_.get(), piece, out.data(), n));
        out.resize(piece < vertex_counts_.size() ? 2 * n : 0);
        return out;
    }
    /** The report of seam `seam`; throws before solve() or for a seam out of range. */
    weft_seam_report seam_report(std::size_t seam) const {
        weft_seam_report out{};
        detail::check(weft_garment_seam_report(handle_.get(), seam, &out));
        return out;
    }
    /** Every seam's report, in the order the seams were added. */
    std::vector<weft_seam_report> seam_report() const {
        std::vector<weft_seam_report> out;
        for (std::size_t k = 0; k < seam_count_; ++k) out.push_back(seam_report(k));
        return out;
    }
    /** The C handle (owned by this object). */
    weft_garment *get() const noexcept { return handle_.get(); }

private:
    using Handle = detail::Handle<weft_garment, weft_garment_free>;
    Handle handle_;
    std::vector<std::size_t> vertex_counts_;
    std::size_t seam_count_ = 0;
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
/** The text a weft_export_*_to_buffer call writes, through the size query. */
template <typename Call>
std::string export_text(Call call) {
    std::size_t needed = 0;
    check(call(nullptr, 0, &needed));
    std::string text(needed, '\0');
    check(call(&text[0], needed, &needed));
    text.resize(needed - 1); // without the NUL
    return text;
}

/** An outline / seam-allowance array through the size query. */
template <typename T, typename Call>
std::vector<T> export_rows(std::size_t width, Call call) {
    std::size_t needed = 0;
    check(call(nullptr, 0, &needed));
    std::vector<T> out(width * needed);
    check(call(out.empty() ? nullptr : out.data(), needed, &needed));
    return out;
}
} // namespace detail

/** The pattern of a solver's current uv, or of a mesh and a uv array (2 doubles per
 *  vertex): SVG, DXF and OBJ as strings or files (written atomically), the outline, the
 *  seam allowance and the boundary report. Throws weft::Error. The solver or mesh is not
 *  copied: it must outlive the Pattern. */
class Pattern {
public:
    explicit Pattern(const Solver &solver) : solver_(solver.get()) {}
    Pattern(const Mesh &mesh, std::vector<double> uv) : mesh_(mesh.get()), uv_(std::move(uv)) {
        if (uv_.size() % 2 != 0) {
            throw Error(WEFT_ERR_INVALID_ARGUMENT, "uv must hold 2 values per vertex");
        }
    }

    std::string svg(const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        return detail::export_text([&](char *b, std::size_t c, std::size_t *n) {
            return solver_ ? weft_export_svg_to_buffer(solver_, &o, b, c, n)
                           : weft_export_svg_uv_to_buffer(mesh_, uv_.data(), rows(), &o, b, c, n);
        });
    }
    std::string dxf(const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        return detail::export_text([&](char *b, std::size_t c, std::size_t *n) {
            return solver_ ? weft_export_dxf_to_buffer(solver_, &o, b, c, n)
                           : weft_export_dxf_uv_to_buffer(mesh_, uv_.data(), rows(), &o, b, c, n);
        });
    }
    std::string obj() const {
        return detail::export_text([&](char *b, std::size_t c, std::size_t *n) {
            return solver_ ? weft_export_obj_to_buffer(solver_, b, c, n)
                           : weft_export_obj_uv_to_buffer(mesh_, uv_.data(), rows(), b, c, n);
        });
    }
    void write_svg(const std::string &path, const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        detail::check(solver_ ? weft_export_svg(solver_, &o, path.c_str())
                              : weft_export_svg_uv(mesh_, uv_.data(), rows(), &o, path.c_str()));
    }
    void write_dxf(const std::string &path, const ExportOptions &options = ExportOptions()) const {
        weft_export_options o = options.get();
        detail::check(solver_ ? weft_export_dxf(solver_, &o, path.c_str())
                              : weft_export_dxf_uv(mesh_, uv_.data(), rows(), &o, path.c_str()));
    }
    void write_obj(const std::string &path) const {
        detail::check(solver_ ? weft_export_obj(solver_, path.c_str())
                              : weft_export_obj_uv(mesh_, uv_.data(), rows(), path.c_str()));
    }
    /** The boundary loop's vertices, counter-clockwise in uv. */
    std::vector<std::uint32_t> outline_vertices() const {
        return detail::export_rows<std::uint32_t>(1, [&](std::uint32_t *v, std::size_t c, std::size_t *n) {
            return solver_ ? weft_outline(solver_, v, nullptr, c, n)
                           : weft_outline_uv(mesh_, uv_.data(), rows(), v, nullptr, c, n);
        });
    }
    /** The boundary loop's uv points, 2 doubles per point. */
    std::vector<double> outline_uv() const {
        return detail::export_rows<double>(2, [&](double *p, std::size_t c, std::size_t *n) {
            return solver_ ? weft_outline(solver_, nullptr, p, c, n)
                           : weft_outline_uv(mesh_, uv_.data(), rows(), nullptr, p, c, n);
        });
    }
    /** The seam-allowance offset, rows (x, y, bulge); max_angle_deg > 0 splits the arcs. */
    std::vector<double> seam_allowance(double distance, double max_angle_deg = 0.0) const {
        return detail::export_rows<double>(3, [&](double *p, std::size_t c, std::size_t *n) {
            return solver_ ? weft_seam_allowance(solver_, distance, max_angle_deg, p, c, n)
                           : weft_seam_allowance_uv(mesh_, uv_.data(), rows(), distance, max_angle_deg, p, c, n);
        });
    }
    /** The boundary stretch from `from` to `to` along the outline (3D and uv lengths). */
    weft_boundary_segment_report boundary_segment(std::uint32_t from, std::uint32_t to) const {
        weft_boundary_segment_report out{};
        detail::check(solver_ ? weft_boundary_segment(solver_, from, to, &out)
                              : weft_boundary_segment_uv(mesh_, uv_.data(), rows(), from, to, &out));
        return out;
    }

private:
    std::size_t rows() const noexcept { return uv_.size() / 2; }
    const weft_solver *solver_ = nullptr;
    const weft_mesh *mesh_ = nullptr;
    std::vector<double> uv_;
};

} // namespace weft

#endif // WEFT_HPP
