use weft::*;
fn load(path: &str) -> Mesh {
    let text = std::fs::read_to_string(path).unwrap();
    let (mut p, mut t) = (vec![], vec![]);
    for l in text.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() == Some(&"v") { p.push([w[1].parse().unwrap(), w[2].parse().unwrap(), w[3].parse().unwrap()]); }
        if w.first() == Some(&"f") {
            let idx: Vec<u32> = w[1..].iter().map(|s| s.split('/').next().unwrap().parse::<u32>().unwrap() - 1).collect();
            for k in 1..idx.len() - 1 { t.push([idx[0], idx[k], idx[k + 1]]); }
        }
    }
    Mesh::new(p, t).unwrap()
}
fn main() {
    for name in std::env::args().skip(1) {
        let t0 = std::time::Instant::now();
        let mesh = load(&name);
        let mut opts = SolverOptions::default();
        if let Ok(m) = std::env::var("METHOD") { opts.method = if m == "arap" { Method::Arap } else { Method::Chebyshev }; }
        let mut s = match Solver::new(&mesh, &Constraints::new(), &opts) { Ok(s) => s, Err(e) => { println!("{name}: {e}"); continue } };
        s.init_lscm().unwrap();
        let e0 = s.error();
        let r = s.flatten().unwrap();
        let e = s.error();
        let h = s.objective_history();
        let mono = h.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12));
        println!("{name}: F={} it={} conv={} avg={:.3e} (lscm {:.3e}) flipped={} total={:.3}s solve={:.3}s mono={mono} obj0={:.3e} objN={:.3e}",
            mesh.triangle_count(), r.iterations, r.converged, e.error_avg, e0.error_avg, e.flipped, t0.elapsed().as_secs_f64(), r.seconds, h[0], h[h.len()-1]);
    }
}
