//! The pattern piece a cutting room needs from a flattening: outline, grain line, seam
//! allowance, and the isolines drawn on it.
//!
//! Shapes: the outline is `#B by 2` uv points (the mesh's boundary loop, counter-clockwise,
//! closed implicitly: the last point connects to the first and is not repeated), with the
//! mesh vertex of each point (`#B`). Its signed area equals the uv area Σ_t area(uv_t).
//! The grain line is two uv points on one line v = const through the outline's centroid
//! (u is the warp, i.e. the grain). A seam allowance is a closed counter-clockwise *bulge
//! polyline*, `#S by 3` rows (x, y, bulge): the segment from row i to row i + 1 is straight
//! for bulge 0, otherwise a circular arc with bulge = tan(θ/4), θ its signed sweep (the DXF
//! convention). It is the outline offset outward by D with round joins at convex corners,
//! so every point of it is at distance exactly D from the outline ("well-formed corners":
//! no spikes, no loops). Offsetting is done by the `cavalier_contours` crate.
//!
//! Errors: `InvalidArgument` for a uv of the wrong length or non-finite values, a
//! non-positive or non-finite allowance, an offset that yields nothing; `NotDisk` for a
//! mesh without exactly one boundary loop.

use crate::error::{Error, ErrorKind, Result};
use crate::isolines::{self, Axis, Isoline};
use crate::mesh::{Mesh, Topology};
use cavalier_contours::polyline::{
    PlineCreation, PlineOffsetOptions, PlineSource, PlineSourceMut, Polyline,
};

/// The boundary of a flattened piece in uv (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// The boundary points in uv, counter-clockwise, `#B by 2`.
    pub points: Vec<[f64; 2]>,
    /// The mesh vertex of each point, `#B`.
    pub vertices: Vec<u32>,
}

/// The uv boundary of `mesh`, counter-clockwise (reversed if the boundary loop, taken in
/// face orientation, runs clockwise in uv, as it does for a mirrored flattening).
pub fn outline(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<Outline> {
    check_uv(mesh, uv)?;
    let topology = Topology::new(mesh);
    if topology.boundary_loops.len() != 1 {
        return Err(Error::new(
            ErrorKind::NotDisk,
            format!(
                "a pattern piece needs exactly one boundary loop, the mesh has {}",
                topology.boundary_loops.len()
            ),
        ));
    }
    let mut vertices = topology.boundary_loops[0].clone();
    let mut points: Vec<[f64; 2]> = vertices.iter().map(|&v| uv[v as usize]).collect();
    if signed_area(&points) < 0.0 {
        vertices.reverse();
        points.reverse();
    }
    Ok(Outline { points, vertices })
}

fn check_uv(mesh: &Mesh, uv: &[[f64; 2]]) -> Result<()> {
    if uv.len() != mesh.vertex_count() {
        return Err(Error::invalid_argument(format!(
            "uv has {} rows, the mesh has {} vertices",
            uv.len(),
            mesh.vertex_count()
        )));
    }
    if let Some(v) = uv
        .iter()
        .position(|w| !(w[0].is_finite() && w[1].is_finite()))
    {
        return Err(
            Error::invalid_argument(format!("uv of vertex {v} is not finite")).at_vertex(v as u32),
        );
    }
    Ok(())
}

/// The signed area of a closed polygon (`#P by 2`, positive when counter-clockwise),
/// computed about the first point for accuracy.
pub fn signed_area(points: &[[f64; 2]]) -> f64 {
    let Some(&o) = points.first() else {
        return 0.0;
    };
    let mut twice = 0.0;
    for i in 1..points.len().saturating_sub(1) {
        let (a, b) = (points[i], points[i + 1]);
        twice += (a[0] - o[0]) * (b[1] - o[1]) - (b[0] - o[0]) * (a[1] - o[1]);
    }
    0.5 * twice
}

/// The area centroid of a closed polygon (`#P by 2`); the vertex mean when the area is 0.
pub fn centroid(points: &[[f64; 2]]) -> [f64; 2] {
    let Some(&o) = points.first() else {
        return [0.0, 0.0];
    };
    let (mut cx, mut cy, mut twice) = (0.0, 0.0, 0.0);
    for i in 1..points.len().saturating_sub(1) {
        let a = [points[i][0] - o[0], points[i][1] - o[1]];
        let b = [points[i + 1][0] - o[0], points[i + 1][1] - o[1]];
        let cross = a[0] * b[1] - b[0] * a[1];
        twice += cross;
        cx += (a[0] + b[0]) * cross;
        cy += (a[1] + b[1]) * cross;
    }
    if twice == 0.0 {
        let n = points.len() as f64;
        let sum = points
            .iter()
            .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        return [sum[0] / n, sum[1] / n];
    }
    [o[0] + cx / (3.0 * twice), o[1] + cy / (3.0 * twice)]
}

/// The grain line: the chord of the outline along u (v = the centroid's v) that contains
/// the centroid (the longest chord on that line when the centroid lies outside a concave
/// piece), shortened by 10% of its length at each end but always containing the centroid.
/// Returns its two end points in uv (start at smaller u; the arrow points towards +u).
pub fn grain_line(outline: &[[f64; 2]]) -> [[f64; 2]; 2] {
    let c = centroid(outline);
    let mut xs: Vec<f64> = Vec::new();
    let n = outline.len();
    for i in 0..n {
        let (a, b) = (outline[i], outline[(i + 1) % n]);
        if (a[1] > c[1]) != (b[1] > c[1]) {
            let t = (c[1] - a[1]) / (b[1] - a[1]);
            xs.push(a[0] + t * (b[0] - a[0]));
        }
    }
    xs.sort_by(f64::total_cmp);
    let chords: Vec<[f64; 2]> = xs.chunks_exact(2).map(|p| [p[0], p[1]]).collect();
    let chord = chords
        .iter()
        .find(|ch| ch[0] <= c[0] && c[0] <= ch[1])
        .or_else(|| {
            chords
                .iter()
                .max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0])))
        })
        .copied()
        .unwrap_or([c[0], c[0]]);
    let margin = 0.1 * (chord[1] - chord[0]);
    let (mut x0, mut x1) = (chord[0] + margin, chord[1] - margin);
    if chord[0] <= c[0] && c[0] <= chord[1] {
        x0 = x0.min(c[0]);
        x1 = x1.max(c[0]);
    }
    [[x0, c[1]], [x1, c[1]]]
}

/// The size of a polygon: the diagonal of its bounding box.
pub fn extent(points: &[[f64; 2]]) -> f64 {
    let (lo, hi) = bounds(points);
    (hi[0] - lo[0]).hypot(hi[1] - lo[1])
}

/// The bounding box `(min, max)` of points; `([0, 0], [0, 0])` for none.
pub fn bounds(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    if points.is_empty() {
        return ([0.0; 2], [0.0; 2]);
    }
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// The outline (counter-clockwise) offset outward by `distance` > 0, as a closed
/// counter-clockwise bulge polyline `#S by 3` (see the module docs).
pub fn seam_allowance(outline: &[[f64; 2]], distance: f64) -> Result<Vec<[f64; 3]>> {
    if !(distance.is_finite() && distance > 0.0) {
        return Err(Error::invalid_argument(format!(
            "the seam allowance must be positive and finite, got {distance}"
        )));
    }
    let scale = extent(outline).max(distance);
    let mut pline: Polyline<f64> = Polyline::with_capacity(outline.len(), true);
    for p in outline {
        pline.add(p[0], p[1], 0.0);
    }
    let eps = 1e-10 * scale;
    let pline = pline.remove_repeat_pos(eps).unwrap_or(pline);
    let options = PlineOffsetOptions {
        handle_self_intersects: true,
        pos_equal_eps: eps,
        offset_dist_eps: 1e-8 * scale,
        ..PlineOffsetOptions::default()
    };
    // Counter-clockwise: a positive offset goes left (inward), so outward is negative.
    let results = pline.parallel_offset_opt(-distance, &options);
    let mut best = results
        .into_iter()
        .max_by(|a, b| a.area().abs().total_cmp(&b.area().abs()))
        .ok_or_else(|| {
            Error::invalid_argument(format!("offsetting the outline by {distance} gave nothing"))
        })?;
    if best.area() < 0.0 {
        best.invert_direction_mut();
    }
    Ok(best.iter_vertexes().map(|v| [v.x, v.y, v.bulge]).collect())
}

/// Points along a closed bulge polyline (`#S by 3`): every vertex, plus points on each arc
/// so that no chord spans more than `max_angle` radians. The result is a closed polygon
/// (`#P by 2`, last point not repeated).
pub fn sample_bulge_polyline(pline: &[[f64; 3]], max_angle: f64) -> Vec<[f64; 2]> {
    let n = pline.len();
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let (a, b) = (pline[i], pline[(i + 1) % n]);
        out.push([a[0], a[1]]);
        let bulge = a[2];
        if bulge == 0.0 {
            continue;
        }
        let sweep = 4.0 * bulge.atan();
        let steps = (sweep.abs() / max_angle.max(1e-3)).ceil() as usize;
        let (center, radius, start) = arc_geometry([a[0], a[1]], [b[0], b[1]], bulge);
        for s in 1..steps {
            let angle = start + sweep * s as f64 / steps as f64;
            out.push([
                center[0] + radius * angle.cos(),
                center[1] + radius * angle.sin(),
            ]);
        }
    }
    out
}

/// Centre, radius and start angle of the arc from `a` to `b` with `bulge` (≠ 0): the centre
/// is at mid + left · (L/2)(1 − bulge²)/(2 bulge), left the unit normal left of a→b, L the
/// chord length; the radius is (L/2)(1 + bulge²)/(2 |bulge|).
pub fn arc_geometry(a: [f64; 2], b: [f64; 2], bulge: f64) -> ([f64; 2], f64, f64) {
    let chord = [b[0] - a[0], b[1] - a[1]];
    let len = chord[0].hypot(chord[1]);
    let left = [-chord[1] / len, chord[0] / len];
    let along = 0.5 * len * (1.0 - bulge * bulge) / (2.0 * bulge);
    let center = [
        0.5 * (a[0] + b[0]) + left[0] * along,
        0.5 * (a[1] + b[1]) + left[1] * along,
    ];
    let radius = 0.5 * len * (1.0 + bulge * bulge) / (2.0 * bulge.abs());
    let start = (a[1] - center[1]).atan2(a[0] - center[0]);
    (center, radius, start)
}

/// What goes on a pattern piece.
#[derive(Debug, Clone, PartialEq)]
pub struct PieceOptions {
    /// The piece name (labels, DXF block and "Piece Name:" text).
    pub name: String,
    /// Seam allowance D in uv units (None: the outline is the cut line).
    pub seam_allowance: Option<f64>,
    /// Isoline spacing h in uv units (None: no isolines).
    pub isoline_spacing: Option<f64>,
    /// Level offsets of the u and v isolines.
    pub isoline_offset: [f64; 2],
}

impl Default for PieceOptions {
    fn default() -> PieceOptions {
        PieceOptions {
            name: "PIECE".to_string(),
            seam_allowance: None,
            isoline_spacing: None,
            isoline_offset: [0.0, 0.0],
        }
    }
}

/// A pattern piece in uv: everything the SVG and DXF writers draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// The piece name.
    pub name: String,
    /// The outline (the sew line when there is a seam allowance, else the cut line).
    pub outline: Outline,
    /// The outline offset outward (the cut line), a bulge polyline `#S by 3`.
    pub seam_allowance: Option<Vec<[f64; 3]>>,
    /// The seam allowance distance (0 without).
    pub seam_distance: f64,
    /// The grain line end points.
    pub grain: [[f64; 2]; 2],
    /// u- then v-isolines (their uv points are drawn).
    pub isolines: Vec<Isoline>,
    /// The uv area of the piece (= the outline's signed area).
    pub area: f64,
    /// Darts: per dart its two sides in uv (polylines from the point to the opening on the
    /// outline), drawn as sew lines; empty from [`Piece::new`] (see
    /// [`crate::darts::DartedPiece::dart_sides`]).
    pub darts: Vec<[Vec<[f64; 2]>; 2]>,
}

impl Piece {
    /// Builds the piece of the flattening `uv` of `mesh`.
    pub fn new(mesh: &Mesh, uv: &[[f64; 2]], options: &PieceOptions) -> Result<Piece> {
        let outline = outline(mesh, uv)?;
        let seam_allowance = match options.seam_allowance {
            Some(d) => Some(seam_allowance(&outline.points, d)?),
            None => None,
        };
        let mut lines = Vec::new();
        if let Some(h) = options.isoline_spacing {
            lines = isolines::isolines(mesh, uv, Axis::U, h, options.isoline_offset[0])?;
            lines.extend(isolines::isolines(
                mesh,
                uv,
                Axis::V,
                h,
                options.isoline_offset[1],
            )?);
        }
        Ok(Piece {
            name: options.name.clone(),
            grain: grain_line(&outline.points),
            area: signed_area(&outline.points),
            outline,
            seam_allowance,
            seam_distance: options.seam_allowance.unwrap_or(0.0),
            isolines: lines,
            darts: Vec::new(),
        })
    }

    /// The cut line as a polygon: the sampled seam allowance (arcs split every 5°), or the
    /// outline without one.
    pub fn cut_polygon(&self) -> Vec<[f64; 2]> {
        match &self.seam_allowance {
            Some(s) => sample_bulge_polyline(s, 5f64.to_radians()),
            None => self.outline.points.clone(),
        }
    }
}

/// The lengths of one stretch of a piece's boundary (see [`boundary_segment`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoundarySegment {
    /// The length on the surface: the sum of the 3D lengths of its edges.
    pub length_3d: f64,
    /// The length in the pattern: the sum of the uv lengths of its edges.
    pub length_uv: f64,
    /// The number of boundary edges it spans.
    pub edges: usize,
}

/// The boundary path of the piece from vertex `from` to vertex `to`, following the outline
/// in its order ([`outline`]: counter-clockwise in uv), with its 3D and uv lengths, so a
/// CAD tool can check that two sides to be sewn have the same length on the surface and in
/// the pattern. `from == to` is the whole loop (the perimeter). Each length is the sum of
/// its edge lengths, edge by edge along the path (so lengths of adjacent stretches add up).
///
/// Errors: those of [`outline`]; `InvalidArgument` naming the vertex when `from` or `to`
/// is out of range or not on the boundary.
pub fn boundary_segment(
    mesh: &Mesh,
    uv: &[[f64; 2]],
    from: u32,
    to: u32,
) -> Result<BoundarySegment> {
    let outline = outline(mesh, uv)?;
    let position = |v: u32| {
        if v as usize >= mesh.vertex_count() {
            return Err(Error::invalid_argument(format!(
                "vertex {v} is out of range (the mesh has {} vertices)",
                mesh.vertex_count()
            ))
            .at_vertex(v));
        }
        outline
            .vertices
            .iter()
            .position(|&w| w == v)
            .ok_or_else(|| {
                Error::invalid_argument(format!("vertex {v} is not on the boundary of the piece"))
                    .at_vertex(v)
            })
    };
    let (start, end) = (position(from)?, position(to)?);
    let n = outline.vertices.len();
    let edges = match (end + n - start) % n {
        0 => n,
        k => k,
    };
    let p = mesh.positions();
    let mut segment = BoundarySegment {
        edges,
        ..BoundarySegment::default()
    };
    for k in 0..edges {
        let (i, j) = ((start + k) % n, (start + k + 1) % n);
        let (a, b) = (outline.vertices[i] as usize, outline.vertices[j] as usize);
        let d = [p[b][0] - p[a][0], p[b][1] - p[a][1], p[b][2] - p[a][2]];
        segment.length_3d += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let (q, r) = (outline.points[i], outline.points[j]);
        segment.length_uv += (r[0] - q[0]).hypot(r[1] - q[1]);
    }
    Ok(segment)
}

#[cfg(test)]
mod boundary_segment_tests {
    use super::*;
    use crate::generate::{cylinder_patch, grid_index};

    #[test]
    fn a_cylinder_arc_has_its_chord_sum_on_the_surface_and_twice_it_in_a_doubled_uv() {
        let (nx, ny, r, sweep) = (12, 4, 2.0, 1.5);
        let (mesh, uv) = cylinder_patch(nx, ny, r, sweep, 3.0);
        let chords = nx as f64 * 2.0 * r * (0.5 * sweep / nx as f64).sin();
        let (a, b) = (grid_index(nx, 0, 0), grid_index(nx, nx, 0));
        let s = boundary_segment(&mesh, &uv, a, b).unwrap();
        assert_eq!(s.edges, nx);
        assert!((s.length_3d - chords).abs() < 1e-12 * chords, "{s:?}");
        assert!((s.length_uv - chords).abs() < 1e-12 * chords, "{s:?}");
        let doubled: Vec<[f64; 2]> = uv.iter().map(|p| [2.0 * p[0], 2.0 * p[1]]).collect();
        let d = boundary_segment(&mesh, &doubled, a, b).unwrap();
        assert!((d.length_uv - 2.0 * chords).abs() < 1e-12 * chords, "{d:?}");
        // The rest of the loop and the whole loop: the perimeter 2 (chords + height).
        let rest = boundary_segment(&mesh, &uv, b, a).unwrap();
        let whole = boundary_segment(&mesh, &uv, a, a).unwrap();
        assert_eq!(rest.edges + s.edges, whole.edges);
        assert!((whole.length_3d - 2.0 * (chords + 3.0)).abs() < 1e-12 * whole.length_3d);
        assert!((rest.length_3d + s.length_3d - whole.length_3d).abs() < 1e-12 * whole.length_3d);
    }

    #[test]
    fn an_interior_or_unknown_vertex_is_named() {
        let (mesh, uv) = cylinder_patch(4, 4, 1.0, 1.0, 1.0);
        let inner = grid_index(4, 2, 2);
        let e = boundary_segment(&mesh, &uv, 0, inner).unwrap_err();
        assert_eq!(
            (e.kind, e.vertex),
            (ErrorKind::InvalidArgument, Some(inner))
        );
        assert!(e
            .message
            .contains(&format!("vertex {inner} is not on the boundary")));
        let e = boundary_segment(&mesh, &uv, 99, 0).unwrap_err();
        assert_eq!(e.vertex, Some(99));
        assert!(e.message.contains("out of range"), "{}", e.message);
    }
}
