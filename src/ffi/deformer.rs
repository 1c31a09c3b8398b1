//! `weft_deformer`: Chebyshev deformation (handles, options, colliders, the step API,
//! positions and per-face stretch / shear).

use super::boundary::{
    ffi_call, ffi_value, free_handle, new_handle, nullable, optional_output, output, query,
    reference, reference_mut, rows_in, slice, uv_rows, write_array, Failure, Rows,
};
use super::mesh::weft_mesh;
use super::status::weft_status;
use crate::{Collider, DeformReport, Deformer, DeformerOptions};

/// Deformation options. Always start from `weft_deformer_options_default()` and change
/// fields, so that fields added in later versions get their defaults.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct weft_deformer_options {
    /// Shear regulariser weight >= 0 (default 0 = off): pulls yarn angles towards 90 deg.
    pub shear_weight: f64,
    /// Bending (bi-Laplacian) weight >= 0, in uv length^2 (default 0 = off).
    pub bending_weight: f64,
    /// Gravity acceleration x, y, z (default 0, 0, 0).
    pub gravity: [f64; 3],
    /// Mass per unit uv area relative to unit stretch stiffness, > 0 (default 1e-3).
    pub density: f64,
    /// Implicit Euler time step >= 0 (default 0 = quasi-static: iterations descend to the
    /// equilibrium; quasi-static gravity needs a handle on every piece).
    pub time_step: f64,
    /// Velocity damping per time step in [0, 1) (default 0).
    pub damping: f64,
    /// Most iterations one `weft_deformer_deform` call runs (default 200; at least 1).
    pub max_iterations: u32,
    /// Stop when no vertex moved more than tolerance * sqrt(uv area) in one iteration
    /// (default 1e-6; 0 disables it).
    pub tolerance: f64,
    /// Distance colliders keep vertices from their surface, >= 0 (default 0).
    pub collision_margin: f64,
}

/// What one `weft_deformer_step` / `weft_deformer_deform` call did.
#[repr(C)]
#[allow(non_camel_case_types)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct weft_deform_report {
    /// Iterations run by this call.
    pub iterations: u32,
    /// Whether the stop rule was met.
    pub converged: bool,
    /// The objective after the last iteration's local step.
    pub objective: f64,
    /// Largest vertex displacement of the last iteration / sqrt(uv area).
    pub change: f64,
    /// Vertices the colliders moved in the last iteration.
    pub pushed: u32,
    /// Wall time of the call in seconds.
    pub seconds: f64,
}

/// A deformation in progress: a copy of the mesh and its uv, the handles, colliders,
/// options and current positions. Create with `weft_deformer_new` or
/// `weft_deformer_new_corner_uv`, release with `weft_deformer_free`.
#[allow(non_camel_case_types)]
pub struct weft_deformer {
    inner: Deformer,
}

fn options_from(o: &DeformerOptions) -> weft_deformer_options {
    weft_deformer_options {
        shear_weight: o.shear_weight,
        bending_weight: o.bending_weight,
        gravity: o.gravity,
        density: o.density,
        time_step: o.time_step,
        damping: o.damping,
        max_iterations: o.max_iterations,
        tolerance: o.tolerance,
        collision_margin: o.collision_margin,
    }
}

fn options_to(o: &weft_deformer_options) -> DeformerOptions {
    // Fields the C struct does not have (added to the core later) keep their defaults.
    #[allow(clippy::needless_update)]
    DeformerOptions {
        shear_weight: o.shear_weight,
        bending_weight: o.bending_weight,
        gravity: o.gravity,
        density: o.density,
        time_step: o.time_step,
        damping: o.damping,
        max_iterations: o.max_iterations,
        tolerance: o.tolerance,
        collision_margin: o.collision_margin,
        ..DeformerOptions::default()
    }
}

/// The default options: no regularisers, no gravity, density 1e-3, quasi-static, no
/// damping, 200 iterations, tolerance 1e-6, no collision margin.
#[no_mangle]
pub extern "C" fn weft_deformer_options_default() -> weft_deformer_options {
    let fallback = options_from(&DeformerOptions::default());
    ffi_value(fallback, || options_from(&DeformerOptions::default()))
}

fn new_deformer(
    out: *mut *mut weft_deformer,
    options: *const weft_deformer_options,
    build: impl FnOnce(&DeformerOptions) -> Result<Deformer, Failure>,
) -> weft_status {
    ffi_call(|| {
        let out = output(out, "out")?;
        let options = nullable(options, "options")?
            .map(options_to)
            .unwrap_or_default();
        let inner = build(&options)?;
        out.write(new_handle(weft_deformer { inner }));
        Ok(())
    })
}

/// Creates a deformer for `mesh` (copied; valid and manifold, any topology) with a uv per
/// vertex (`vertex_count x 2` doubles; `vertex_count` must equal the mesh's) defining the
/// yarns, and `options` (NULL for the defaults). Positions start at the mesh's. Fails with
/// `WEFT_ERR_INVALID_MESH` or `WEFT_ERR_INVALID_ARGUMENT` (a face with zero uv area, named).
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_new(
    mesh: *const weft_mesh,
    uv: *const f64,
    vertex_count: usize,
    options: *const weft_deformer_options,
    out: *mut *mut weft_deformer,
) -> weft_status {
    new_deformer(out, options, |o| {
        let mesh = reference(mesh, "mesh")?;
        let expected = mesh.inner.vertex_count();
        let rows = uv_rows(uv, vertex_count, expected, "the mesh")?;
        Ok(Deformer::new(&mesh.inner, &rows, o)?)
    })
}

/// As `weft_deformer_new` with a uv per face corner: `triangle_count x 3 x 2` doubles (u v
/// of corner 0, 1, 2 of face 0, then face 1, ...), for a mesh cut open only in uv (e.g. a
/// closed cylinder whose seam vertices have two uv). Positions stay one per vertex, so the
/// seam stays welded.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_new_corner_uv(
    mesh: *const weft_mesh,
    corner_uv: *const f64,
    triangle_count: usize,
    options: *const weft_deformer_options,
    out: *mut *mut weft_deformer,
) -> weft_status {
    new_deformer(out, options, |o| {
        let mesh = reference(mesh, "mesh")?;
        let expected = (mesh.inner.triangle_count(), "the mesh", "triangles");
        let uv = rows_in::<6>(corner_uv, triangle_count, expected, "corner_uv")?;
        let rows: Vec<[[f64; 2]; 3]> = uv
            .iter()
            .map(|r| [[r[0], r[1]], [r[2], r[3]], [r[4], r[5]]])
            .collect();
        Ok(Deformer::with_corner_uv(&mesh.inner, &rows, o)?)
    })
}

/// Releases a deformer. NULL is a no-op.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_free(deformer: *mut weft_deformer) {
    ffi_value((), || free_handle(deformer, "deformer"))
}

/// Replaces the options (NULL is an error). The next step refactors only when the shear or
/// bending weight, the time step or the density changed.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_set_options(
    deformer: *mut weft_deformer,
    options: *const weft_deformer_options,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let o = reference(options, "options")?;
        d.inner.set_options(&options_to(o))?;
        Ok(())
    })
}

fn handle_rows(
    vertices: *const u32,
    targets: *const f64,
    count: usize,
) -> Result<Vec<(u32, [f64; 3])>, Failure> {
    if count == 0 {
        return Ok(Vec::new());
    }
    let len = count
        .checked_mul(3)
        .ok_or_else(|| Failure::invalid("count is too large"))?;
    let v = slice(vertices, count, "vertices")?;
    let t = slice(targets, len, "targets")?;
    Ok(v.iter()
        .zip(t.chunks_exact(3))
        .map(|(&v, p)| (v, [p[0], p[1], p[2]]))
        .collect())
}

/// Replaces the handles: `vertices[i]` (0-based) is pinned to `targets[3i .. 3i+3]`.
/// `count` 0 removes all handles (the pointers may then be NULL). The next step refactors
/// only when the set of handle vertices changed. Fails naming a vertex that is out of
/// range, unused, repeated or has a non-finite target.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_set_handles(
    deformer: *mut weft_deformer,
    vertices: *const u32,
    targets: *const f64,
    count: usize,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let rows = handle_rows(vertices, targets, count)?;
        d.inner.set_handles(&rows)?;
        Ok(())
    })
}

/// Moves the targets of existing handles (`count` vertices, `targets` `count x 3`): no
/// refactorisation. Fails (changing nothing) when a vertex is not a handle.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_move_handles(
    deformer: *mut weft_deformer,
    vertices: *const u32,
    targets: *const f64,
    count: usize,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let rows = handle_rows(vertices, targets, count)?;
        let mut moved = d.inner.handles().to_vec();
        for &(v, p) in &rows {
            match moved.iter_mut().find(|h| h.0 == v) {
                Some(h) => h.1 = p,
                None => {
                    return Err(Failure::invalid(format!(
                        "vertex {v} is not a handle (set it with weft_deformer_set_handles)"
                    )))
                }
            }
        }
        // Same vertex set: no refactorisation; targets validated as in set_handles.
        d.inner.set_handles(&moved)?;
        Ok(())
    })
}

/// Adds a plane collider: the half-space behind the plane through `point[3]` with outward
/// `normal[3]` (non-zero).
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_add_plane(
    deformer: *mut weft_deformer,
    point: *const f64,
    normal: *const f64,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let p = slice(point, 3, "point")?;
        let n = slice(normal, 3, "normal")?;
        let c = Collider::plane([p[0], p[1], p[2]], [n[0], n[1], n[2]])?;
        d.inner.add_collider(c);
        Ok(())
    })
}

/// Adds a sphere collider around `center[3]` with `radius` > 0.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_add_sphere(
    deformer: *mut weft_deformer,
    center: *const f64,
    radius: f64,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let c = slice(center, 3, "center")?;
        let s = Collider::sphere([c[0], c[1], c[2]], radius)?;
        d.inner.add_collider(s);
        Ok(())
    })
}

/// Adds a triangle-mesh collider (copied): the inside of a closed mesh whose
/// counter-clockwise corners give the outward normal.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_add_mesh_collider(
    deformer: *mut weft_deformer,
    mesh: *const weft_mesh,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let m = reference(mesh, "mesh")?;
        let c = Collider::mesh(&m.inner)?;
        d.inner.add_collider(c);
        Ok(())
    })
}

/// Removes all colliders.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_clear_colliders(
    deformer: *mut weft_deformer,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        d.inner.clear_colliders();
        Ok(())
    })
}

fn report_from(r: DeformReport) -> weft_deform_report {
    weft_deform_report {
        iterations: r.iterations,
        converged: r.converged,
        objective: r.objective,
        change: r.change,
        pushed: r.pushed,
        seconds: r.seconds,
    }
}

fn run(
    deformer: *mut weft_deformer,
    report: *mut weft_deform_report,
    body: impl FnOnce(&mut Deformer) -> crate::Result<DeformReport>,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let report = optional_output(report, "report")?;
        let r = body(&mut d.inner)?;
        if let Some(out) = report {
            out.write(report_from(r));
        }
        Ok(())
    })
}

/// Runs up to `iterations` local-global iterations (one time step each with dynamics),
/// fewer when the stop rule is met. `report` (nullable) receives what the call did, on
/// success only. On failure the positions are those of the last completed iteration.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_step(
    deformer: *mut weft_deformer,
    iterations: u32,
    report: *mut weft_deform_report,
) -> weft_status {
    run(deformer, report, |d| d.step(iterations))
}

/// Iterates until the stop rule holds or `max_iterations` iterations have run.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_deform(
    deformer: *mut weft_deformer,
    report: *mut weft_deform_report,
) -> weft_status {
    run(deformer, report, |d| d.deform())
}

/// The mesh's vertex count (the rows of the positions); 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_vertex_count(deformer: *const weft_deformer) -> usize {
    query(deformer, "deformer", 0, |d| d.inner.mesh().vertex_count())
}

/// The mesh's triangle count (the length of per-face outputs); 0 for NULL.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_triangle_count(deformer: *const weft_deformer) -> usize {
    query(deformer, "deformer", 0, |d| d.inner.mesh().triangle_count())
}

/// Copies the current positions into `positions_out` (`capacity x 3` doubles).
/// Count: `weft_deformer_vertex_count`. The getter protocol of the header's preamble:
/// (NULL, 0) is a size query, `WEFT_ERR_BUFFER_TOO_SMALL` (buffer untouched) below the count.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_get_positions(
    deformer: *const weft_deformer,
    positions_out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let x = reference(deformer, "deformer")?.inner.positions();
        let rows = Rows::new("positions_out", 3, "vertices", "weft_deformer_vertex_count");
        write_array(positions_out, capacity, x.len(), &rows, || {
            x.iter().flatten().copied()
        })
    })
}

/// Replaces the current positions (`vertex_count x 3` finite doubles, `vertex_count` equal
/// to the mesh's) and zeroes the velocities.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_set_positions(
    deformer: *mut weft_deformer,
    positions: *const f64,
    vertex_count: usize,
) -> weft_status {
    ffi_call(|| {
        let d = reference_mut(deformer, "deformer")?;
        let expected = (d.inner.mesh().vertex_count(), "the mesh", "vertices");
        let rows = rows_in::<3>(positions, vertex_count, expected, "positions")?;
        d.inner.set_positions(&rows)?;
        Ok(())
    })
}

/// Writes the yarn stretch of every face of the current positions: `capacity x 2` doubles
/// (length on the surface of a unit step along u, then along v; 1 = no stretch).
/// Count: `weft_deformer_triangle_count`. Otherwise as `weft_deformer_get_positions`.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_face_stretch(
    deformer: *const weft_deformer,
    out: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let d = reference(deformer, "deformer")?;
        let n = d.inner.mesh().triangle_count();
        let rows = Rows::new("out", 2, "triangles", "weft_deformer_triangle_count");
        write_array(out, capacity, n, &rows, || {
            d.inner.face_stretch().into_iter().flatten()
        })
    })
}

/// Writes the shear angle |90 deg - yarn angle| of every face of the current positions in
/// degrees (`capacity` doubles). Count: `weft_deformer_triangle_count`. Otherwise as
/// `weft_deformer_get_positions`.
#[no_mangle]
pub unsafe extern "C" fn weft_deformer_shear_angles(
    deformer: *const weft_deformer,
    out_deg: *mut f64,
    capacity: usize,
) -> weft_status {
    ffi_call(|| {
        let d = reference(deformer, "deformer")?;
        let n = d.inner.mesh().triangle_count();
        let rows = Rows::new("out_deg", 1, "triangles", "weft_deformer_triangle_count");
        write_array(out_deg, capacity, n, &rows, || d.inner.shear_angles_deg())
    })
}
