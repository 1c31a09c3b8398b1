//! Construction, validation and (for valid disks) a few solver iterations on arbitrary and
//! near-valid meshes, constraints and options. Never a panic; every refusal has the right
//! kind and names the element it carries; a solver run that succeeds leaves finite uv on
//! every referenced vertex; a failed run (`SolveFailed`) leaves the previous uv intact.
#![no_main]

#[path = "common.rs"]
mod common;

use arbitrary::Arbitrary;
use common::{build, names_elements, MeshSpec};
use libfuzzer_sys::fuzz_target;
use weft::{Constraints, ErrorKind, LscmWeighting, Mesh, Method, Solver, SolverOptions};

#[derive(Arbitrary, Debug)]
struct Input {
    mesh: MeshSpec,
    pins: Vec<(u16, f64, f64)>,
    same_u: Vec<Vec<u16>>,
    same_v: Vec<Vec<u16>>,
    method: u8,
    max_iterations: u8,
    tolerance: f64,
    shear_limit_deg: f64,
    anderson_history: u8,
    area_squared: bool,
    warm_start: Option<Vec<[f64; 2]>>,
    steps: u8,
}

fuzz_target!(|input: Input| {
    let (positions, triangles) = build(&input.mesh);
    let mesh = match Mesh::new(positions.clone(), triangles.clone()) {
        Ok(m) => m,
        Err(e) => {
            assert_eq!(e.kind, ErrorKind::InvalidMesh, "{e:?}");
            let empty = positions.is_empty() || triangles.is_empty();
            assert!(
                empty || e.vertex.is_some() || e.face.is_some(),
                "unnamed: {e:?}"
            );
            assert!(names_elements(&e.message, e.vertex, e.face), "{e:?}");
            return;
        }
    };
    let report = mesh.validate();
    let _ = report.to_string();
    for p in &report.problems {
        assert!(names_elements(&p.message, p.vertex, p.face), "{p:?}");
    }
    assert!(report
        .unreferenced_vertices
        .iter()
        .all(|&v| (v as usize) < mesh.vertex_count()));

    let nv = mesh.vertex_count();
    let mut c = Constraints::new();
    for &(v, u, w) in input.pins.iter().take(4) {
        // Mostly in range (so contradictions are reachable), sometimes one past the end.
        c.pin_uv(v as u32 % (nv as u32 + 1), u, w);
    }
    for line in input.same_u.iter().take(3) {
        let l: Vec<u32> = line
            .iter()
            .take(6)
            .map(|&v| v as u32 % (nv as u32 + 1))
            .collect();
        c.same_u(&l);
    }
    for line in input.same_v.iter().take(3) {
        let l: Vec<u32> = line
            .iter()
            .take(6)
            .map(|&v| v as u32 % (nv as u32 + 1))
            .collect();
        c.same_v(&l);
    }
    let options = SolverOptions {
        method: [Method::Chebyshev, Method::Arap, Method::Lscm][input.method as usize % 3],
        max_iterations: input.max_iterations as u32 % 12,
        tolerance: input.tolerance,
        shear_limit_deg: input.shear_limit_deg,
        anderson_history: input.anderson_history as u32 % 56,
        lscm_weighting: if input.area_squared {
            LscmWeighting::AreaSquared
        } else {
            LscmWeighting::Area
        },
        ..SolverOptions::default()
    };
    let mut solver = match Solver::new(&mesh, &c, &options) {
        Ok(s) => s,
        Err(e) => {
            assert!(
                matches!(
                    e.kind,
                    ErrorKind::InvalidArgument
                        | ErrorKind::InvalidMesh
                        | ErrorKind::NotDisk
                        | ErrorKind::InvalidConstraints
                ),
                "{e:?}"
            );
            assert!(names_elements(&e.message, e.vertex, e.face), "{e:?}");
            // Bad arguments and conflicting constraints are refused whatever the mesh.
            if !matches!(
                e.kind,
                ErrorKind::InvalidArgument | ErrorKind::InvalidConstraints
            ) {
                assert!(
                    !report.is_valid(),
                    "Solver::new refused a mesh validate() accepts: {e:?}"
                );
            }
            return;
        }
    };
    assert!(
        report.is_valid(),
        "Solver::new accepted an invalid mesh: {report}"
    );
    let referenced: Vec<bool> = {
        let mut r = vec![false; nv];
        mesh.triangles()
            .iter()
            .flatten()
            .for_each(|&v| r[v as usize] = true);
        r
    };
    if let Some(uv) = &input.warm_start {
        let mut rows: Vec<[f64; 2]> = uv.iter().take(nv).copied().collect();
        rows.resize(nv, [0.0, 0.0]);
        if let Err(e) = solver.set_uv(&rows) {
            assert_eq!(e.kind, ErrorKind::InvalidArgument, "{e:?}");
            assert!(names_elements(&e.message, e.vertex, e.face), "{e:?}");
        }
    }
    for _ in 0..(1 + input.steps % 3) {
        match solver.step(1 + input.steps as u32 % 4) {
            Ok(r) => {
                for (v, w) in solver.uv().iter().enumerate() {
                    assert!(
                        !referenced[v] || (w[0].is_finite() && w[1].is_finite()),
                        "non-finite uv at vertex {v}: {w:?} ({r:?})"
                    );
                }
                assert!(!r.objective.is_nan(), "NaN objective {r:?}");
            }
            Err(e) => {
                assert!(
                    matches!(
                        e.kind,
                        ErrorKind::SolveFailed
                            | ErrorKind::InvalidArgument
                            | ErrorKind::InvalidConstraints
                    ),
                    "{e:?}"
                );
                // Constraints checked when the global step is first built: a forced fold
                // names its face, two vertices forced to coincide name the vertex.
                if e.kind == ErrorKind::InvalidConstraints {
                    assert!(e.face.is_some() || e.vertex.is_some(), "{e:?}");
                    assert!(names_elements(&e.message, e.vertex, e.face), "{e:?}");
                    assert!(!e.message.contains("  "), "{e:?}");
                }
                if e.kind == ErrorKind::SolveFailed {
                    // A failed call keeps the uv of its last completed iteration (the call's
                    // start if none completed): never a corrupted, non-finite one.
                    for (v, w) in solver.uv().iter().enumerate() {
                        assert!(
                            !referenced[v] || (w[0].is_finite() && w[1].is_finite()),
                            "a failed solve left non-finite uv at vertex {v}: {w:?}"
                        );
                    }
                }
                return;
            }
        }
    }
    let _ = solver.error();
    let _ = solver.face_metrics();
});
