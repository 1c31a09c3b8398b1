//! The Tutte embedding (Tutte 1963; Floater 1997, "Parametrization and smooth
//! approximation of surface triangulations"): a flip-free start for a disk.
//!
//! The boundary loop is placed on a circle, each vertex at the angle of its arc length
//! along the loop (3D edge lengths), the circle's area equal to the surface's so the
//! start has the right size; every interior vertex is the average of its neighbours
//! (uniform weights). With the boundary on a strictly convex polygon and positive
//! weights, the piecewise-linear map is a bijection onto the polygon (Floater 2003, "One-
//! to-one piecewise linear mappings over triangulations"): no face inverts or
//! collapses and the outline is simple. Uniform weights make the interior system the
//! graph Laplacian restricted to the interior vertices, symmetric positive definite, so
//! it is solved by the sparse Cholesky factorisation, two columns (u and v) at once.
//!
//! Shapes: the result is `#V by 2`, unreferenced vertices at (0, 0).

use crate::error::{Error, Result};
use crate::linalg::SparseCholesky;
use crate::mesh::{Mesh, Topology};

/// The Tutte embedding of the disk `mesh` whose surface area is `area`, oriented so that
/// every face has positive signed area (the orientation of the face frames).
pub fn tutte_embedding(mesh: &Mesh, topology: &Topology, area: f64) -> Result<Vec<[f64; 2]>> {
    let n = mesh.vertex_count();
    let Some(outline) = topology.boundary_loops.first() else {
        return Err(Error::invalid_argument(
            "the Tutte start needs a boundary loop; the mesh has none",
        ));
    };
    let p = mesh.positions();
    let length = |a: u32, b: u32| {
        let (a, b) = (p[a as usize], p[b as usize]);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let m = outline.len();
    let perimeter: f64 = (0..m)
        .map(|i| length(outline[i], outline[(i + 1) % m]))
        .sum();
    let radius = (area / std::f64::consts::PI).sqrt();
    let mut uv = vec![[0.0; 2]; n];
    // The loop follows the faces' orientation, so increasing angles make it
    // counterclockwise, the faces positive.
    let mut arc = 0.0;
    for i in 0..m {
        let angle = if perimeter > 0.0 {
            std::f64::consts::TAU * arc / perimeter
        } else {
            std::f64::consts::TAU * i as f64 / m as f64
        };
        uv[outline[i] as usize] = [radius * angle.cos(), radius * angle.sin()];
        arc += length(outline[i], outline[(i + 1) % m]);
    }
    // Interior unknowns, numbered in vertex order.
    let mut index = vec![u32::MAX; n];
    let mut interior: Vec<u32> = Vec::new();
    for v in 0..n as u32 {
        if topology.referenced[v as usize] && !topology.is_boundary_vertex(v) {
            index[v as usize] = interior.len() as u32;
            interior.push(v);
        }
    }
    let k = interior.len();
    if k == 0 {
        return Ok(uv);
    }
    let mut upper: Vec<(u32, u32, f64)> = Vec::new();
    let mut rhs = vec![0.0; 2 * k];
    for (i, &v) in interior.iter().enumerate() {
        let neighbours = topology.neighbors(v);
        upper.push((i as u32, i as u32, neighbours.len() as f64));
        for &w in neighbours {
            let j = index[w as usize];
            if j == u32::MAX {
                let b = uv[w as usize];
                rhs[i] += b[0];
                rhs[k + i] += b[1];
            } else if (i as u32) < j {
                upper.push((i as u32, j, -1.0));
            }
        }
    }
    let mut chol = SparseCholesky::factor(k, upper, 2)?;
    chol.solve_in_place(&mut rhs, 2)?;
    for (i, &v) in interior.iter().enumerate() {
        uv[v as usize] = [rhs[i], rhs[k + i]];
    }
    Ok(uv)
}
