//! The authors' meshes (DESIGN.md §3): weft must match or beat the paper's code's error and
//! flip no more faces. Skipped, with a note, where ../shared/meshes is absent.

mod common;
use common::*;
use weft::{Constraints, Method};

fn check(name: &str, authors_error_avg: f64, authors_flipped: u32) {
    let Some(mesh) = shared_mesh(name) else {
        return;
    };
    let t = std::time::Instant::now();
    let s = solve(&mesh, &Constraints::new(), &options(Method::Chebyshev));
    let e = s.error();
    println!(
        "{name}: {} faces, {} iterations, {:.2} s, error_avg {:e} (authors {authors_error_avg:e}), flipped {} (authors {authors_flipped})",
        mesh.triangle_count(),
        s.iterations(),
        t.elapsed().as_secs_f64(),
        e.error_avg,
        e.flipped
    );
    assert!(
        e.error_avg <= authors_error_avg,
        "{name}: error_avg {:e} > authors' {authors_error_avg:e}",
        e.error_avg
    );
    assert!(
        e.flipped <= authors_flipped,
        "{name}: {} flipped faces > authors' {authors_flipped}",
        e.flipped
    );
    assert_non_increasing(name, s.objective_history(), area(&mesh));
}

#[test]
fn pringles2_matches_the_authors() {
    check("pringles2.obj", 5.91e-5, 0);
}

#[test]
fn cathead_matches_the_authors() {
    check("cathead.obj", 8.15e-1, 1);
}

#[test]
fn octo_cut2_matches_the_authors() {
    check("Octo_cut2.obj", 2.87e-1, 26);
}

#[test]
fn bob_matches_the_authors() {
    check("bob.obj", 1.01e-1, 0);
}
