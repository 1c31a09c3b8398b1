//! Chebyshev deformation (paper Sec. 5.3, Eq. 14): move a piece
//! of woven fabric in 3D while its yarns keep their length and the weave shears.
//!
//! Unknowns: the 3D positions x (`#V by 3`, one per original vertex). Fixed: a uv per face
//! corner (from a flattening, or given) that defines the yarns; see `domain.rs` for the
//! per-corner case (a cylinder cut open only in uv keeps its welded seam). Each iteration:
//! - local (`local.rs`): per face J_t = ∂x/∂(u, v), target C_t = J_t with unit columns, and
//!   with the shear regulariser R_t, the nearest orthonormal-column 3×2 matrix;
//! - global (`global.rs`): minimise
//!   Σ A_t (‖J_t − C_t‖² + w_s ‖J_t − R_t‖²) + w_b·bending (`bending.rs`) + forces
//!   (`dynamics.rs`) over the free vertices, handles and anchors eliminated. The matrix
//!   Q = (1 + w_s) L + w_b Lᵀ M⁻¹ L (+ M/h²) is factored once per handle set and options;
//!   moving handle targets only changes the right-hand side;
//! - push-out of the colliders (`colliders.rs`), then (with dynamics) the velocity update.
//!
//! Without dynamics (time step 0) and without colliders, the objective (recorded right
//! after each local step, [`Deformer::objective_history`]) never increases while the
//! handles stay put. A component with no handle and no inertia is anchored at one vertex
//! (its translation is free); quasi-static gravity then has no equilibrium and is refused.
//!
//! One deformer is used by one thread at a time; distinct deformers are independent.
//!
//! Files: the options and report (`options.rs`), the stateful [`Deformer`] (`deformer.rs`),
//! the local step (`local.rs`), the global step (`global.rs`), and the terms and constraints
//! they use (`bending.rs`, `dynamics.rs`, `colliders.rs`, `handles.rs`, `domain.rs`).

// Private: the steps and terms are no API (every public item is semver surface); what a
// program uses is re-exported below.
mod bending;
mod colliders;
mod deformer;
mod domain;
mod dynamics;
mod global;
mod handles;
mod local;
mod options;

pub use colliders::Collider;
pub use deformer::Deformer;
pub use domain::{corner_uv_from_vertex_uv, Jacobian, UvDomain};
pub use handles::parse_handles;
pub use options::{DeformReport, DeformerOptions};
