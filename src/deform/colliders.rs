//! Colliders and the push-out that runs after every global step.
//!
//! A collider is a solid: the half-space behind a plane (`(p − point)·normal < 0`), a ball,
//! or the inside of a closed triangle mesh whose counter-clockwise corners give the outward
//! normal (inside test by angle-weighted pseudo-normals, closest point through a BVH: both
//! from parry3d-f64). A vertex found inside (or closer than `margin` to the surface) is moved
//! to the closest surface point, `margin` along the outward direction. Handles are never
//! moved. The push-out is a projection, not part of the objective: with colliders the
//! objective is no longer guaranteed to decrease.
//!
//! Shapes: positions `#V by 3`; a mesh collider copies its `#V by 3` / `#F by 3` arrays.

use crate::error::{Error, Result};
use crate::geometry::{dot3, norm3, scale3, sub3};
use crate::linalg::CHUNK;
use crate::mesh::Mesh;
use crate::parallel::prelude::*;
use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

/// A solid the cloth may not enter.
#[derive(Clone)]
pub enum Collider {
    /// The half-space behind the plane through `point` with unit `normal` (pointing out).
    Plane { point: [f64; 3], normal: [f64; 3] },
    /// The ball of `radius` around `center`.
    Sphere { center: [f64; 3], radius: f64 },
    /// The inside of a closed, outward-oriented triangle mesh.
    Mesh(Box<TriMesh>),
}

impl std::fmt::Debug for Collider {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Collider::Plane { point, normal } => f
                .debug_struct("Plane")
                .field("point", point)
                .field("normal", normal)
                .finish(),
            Collider::Sphere { center, radius } => f
                .debug_struct("Sphere")
                .field("center", center)
                .field("radius", radius)
                .finish(),
            Collider::Mesh(m) => write!(f, "Mesh({} triangles)", m.indices().len()),
        }
    }
}

fn finite(a: &[f64]) -> bool {
    a.iter().all(|v| v.is_finite())
}

impl Collider {
    /// A plane collider; `normal` need not be unit length but must be non-zero.
    pub fn plane(point: [f64; 3], normal: [f64; 3]) -> Result<Collider> {
        let n = norm3(normal);
        if !(finite(&point) && finite(&normal) && n > 0.0) {
            return Err(Error::invalid_argument(
                "a plane collider needs a finite point and a finite non-zero normal",
            ));
        }
        Ok(Collider::Plane {
            point,
            normal: scale3(normal, 1.0 / n),
        })
    }

    /// A sphere collider; `radius > 0`.
    pub fn sphere(center: [f64; 3], radius: f64) -> Result<Collider> {
        if !(finite(&center) && radius.is_finite() && radius > 0.0) {
            return Err(Error::invalid_argument(format!(
                "a sphere collider needs a finite center and a radius > 0, got {radius}"
            )));
        }
        Ok(Collider::Sphere { center, radius })
    }

    /// A triangle-mesh collider (the mesh is copied into a BVH). It should be closed and
    /// outward oriented; for an open mesh "inside" means behind the nearest face.
    pub fn mesh(mesh: &Mesh) -> Result<Collider> {
        let vertices = mesh
            .positions()
            .iter()
            .map(|p| Vector::new(p[0], p[1], p[2]))
            .collect();
        let trimesh =
            TriMesh::with_flags(vertices, mesh.triangles().to_vec(), TriMeshFlags::ORIENTED)
                .map_err(|e| Error::invalid_mesh(format!("mesh collider: {e}")))?;
        Ok(Collider::Mesh(Box::new(trimesh)))
    }

    /// The pushed-out position of `p`, or None when `p` is outside (by at least `margin`).
    pub fn push_out(&self, p: [f64; 3], margin: f64) -> Option<[f64; 3]> {
        match self {
            Collider::Plane { point, normal } => {
                let d = dot3(sub3(p, *point), *normal);
                (d < margin).then(|| {
                    let s = margin - d;
                    [
                        p[0] + s * normal[0],
                        p[1] + s * normal[1],
                        p[2] + s * normal[2],
                    ]
                })
            }
            Collider::Sphere { center, radius } => {
                let r = sub3(p, *center);
                let d = norm3(r);
                let target = radius + margin;
                (d < target).then(|| {
                    // At the very centre any direction is as good: take +z.
                    let dir = if d > 0.0 {
                        scale3(r, 1.0 / d)
                    } else {
                        [0.0, 0.0, 1.0]
                    };
                    [
                        center[0] + target * dir[0],
                        center[1] + target * dir[1],
                        center[2] + target * dir[2],
                    ]
                })
            }
            Collider::Mesh(m) => {
                let q = Vector::new(p[0], p[1], p[2]);
                let proj = m.project_local_point(q, false);
                let s = [proj.point.x, proj.point.y, proj.point.z];
                let offset = sub3(p, s);
                let d = norm3(offset);
                if !proj.is_inside && d >= margin {
                    return None;
                }
                if margin == 0.0 || d == 0.0 {
                    return Some(s);
                }
                // Outward direction: from the point to the surface when inside.
                let dir = scale3(offset, if proj.is_inside { -1.0 / d } else { 1.0 / d });
                Some([
                    s[0] + margin * dir[0],
                    s[1] + margin * dir[1],
                    s[2] + margin * dir[2],
                ])
            }
        }
    }
}

/// Pushes every movable vertex out of every collider (in the given order, once each);
/// returns how many vertices moved.
pub fn push_out_all(
    colliders: &[Collider],
    x: &mut [[f64; 3]],
    movable: &[bool],
    margin: f64,
) -> u32 {
    if colliders.is_empty() {
        return 0;
    }
    crate::parallel::install(|| {
        x.par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, chunk)| {
                let mut moved = 0;
                for (k, p) in chunk.iter_mut().enumerate() {
                    if !movable[c * CHUNK + k] {
                        continue;
                    }
                    let mut hit = false;
                    for col in colliders {
                        if let Some(q) = col.push_out(*p, margin) {
                            *p = q;
                            hit = true;
                        }
                    }
                    moved += u32::from(hit);
                }
                moved
            })
            .sum()
    })
}
