use std::time::Instant;
use weft::flatten::drape::{self, Seed};
use weft::geometry::FaceGeometry;
use weft::mesh::Topology;
use weft::{generate, Constraints, Mesh, Solver, SolverOptions};
fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let mesh = if a[0].ends_with(".obj") {
        Mesh::from_file(&a[0]).unwrap()
    } else {
        generate::bodice_front(48, 5)
    };
    let g: Vec<f64> = a[1..4].iter().map(|x| x.parse().unwrap()).collect();
    let g = [g[0], g[1], g[2]];
    let topology = Topology::new(&mesh);
    let geometry = FaceGeometry::new(&mesh);
    let mut c = Constraints::new();
    c.set_grain(g, None);
    let o = SolverOptions::default();
    let mut s = Solver::new(&mesh, &c, &o).unwrap();
    let t = Instant::now();
    s.init_lscm().unwrap();
    println!(
        "init_lscm {:.4}s error {:e} flipped {}",
        t.elapsed().as_secs_f64(),
        s.error().error_avg,
        s.error().flipped
    );
    let t = Instant::now();
    s.init_drape().unwrap();
    println!(
        "init_drape {:.4}s error {:e} flipped {}",
        t.elapsed().as_secs_f64(),
        s.error().error_avg,
        s.error().flipped
    );
    let r = s.grain_report().unwrap();
    let seed = Seed {
        vertex: r.vertex,
        direction: r.direction,
        warp_path: None,
        weft_path: None,
    };
    let h = drape::default_yarn_length(&mesh, &topology);
    let t = Instant::now();
    let net = drape::drape(&mesh, &topology, &geometry, &seed, h, 30f64.to_radians());
    let t1 = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let uv = net.vertex_uv(&mesh, &topology.referenced);
    println!(
        "drape {t1:.4}s ({} nodes), vertex_uv {:.4}s, reached {} of {}",
        net.len(),
        t.elapsed().as_secs_f64(),
        uv.iter().flatten().count(),
        mesh.vertex_count()
    );
    let rep = s.flatten().unwrap();
    println!(
        "flatten {} it, {:e}, angle {}",
        rep.iterations,
        rep.error_avg,
        s.grain_report().unwrap().angle_deg
    );
}
