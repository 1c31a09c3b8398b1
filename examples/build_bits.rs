//! The bits one build of weft computes, a line per stage: a 64-bit FNV-1a hash of every
//! f64's bit pattern (and integer) the stage produces, with their count. Two builds whose
//! lines are equal computed the same bits; `scripts/serial-bits.sh` runs it from the
//! default (rayon) build and from the one without the `parallel` feature and compares.
//!
//! The meshes are large enough for every parallel path of the library (18240 faces: above
//! `PARALLEL_SETUP_FROM_FACES` and many chunks of `CHUNK` faces), the iterations few enough
//! for a run under a second.
//!
//! ```text
//! cargo run --release --example build_bits
//! cargo run --release --no-default-features --features test-meshes --example build_bits
//! ```

use weft::constraints::Grain;
use weft::garment::{Garment, GarmentOptions};
use weft::{generate, isolines, Axis, Collider, Constraints, Deformer, DeformerOptions};
use weft::{Solver, SolverOptions};

/// FNV-1a over 64-bit words (Fowler, Noll, Vo), with the number of words hashed.
struct Bits {
    hash: u64,
    words: usize,
}

impl Bits {
    fn new() -> Self {
        Bits {
            hash: 0xcbf2_9ce4_8422_2325,
            words: 0,
        }
    }

    fn word(&mut self, w: u64) {
        for byte in w.to_le_bytes() {
            self.hash ^= u64::from(byte);
            self.hash = self.hash.wrapping_mul(0x0100_0000_01b3);
        }
        self.words += 1;
    }

    fn floats<X: std::borrow::Borrow<f64>>(mut self, xs: impl IntoIterator<Item = X>) -> Self {
        for x in xs {
            self.word(x.borrow().to_bits());
        }
        self
    }

    fn line(&self, stage: &str) {
        println!("{stage}: {:016x} ({} words)", self.hash, self.words);
    }
}

fn main() {
    // Accepted by both builds; the serial one computes on the calling thread regardless.
    weft::set_threads(2).expect("a valid count");
    // 18240 faces, cut open to a disk.
    let sphere = generate::hemisphere(48, 1.0);
    let cut = weft::cut_to_disk(&sphere).expect("a disk");
    let piece = cut.mesh();
    let options = SolverOptions {
        max_iterations: 8,
        ..SolverOptions::default()
    };

    let mut solver = Solver::new(piece, &Constraints::new(), &options).expect("valid");
    let report = solver.flatten().expect("flattens");
    let uv = solver.uv().to_vec();
    let mut bits = Bits::new().floats(uv.iter().flatten());
    bits.word(u64::from(report.iterations));
    bits.line("flatten uv");
    let metrics = solver.face_metrics();
    Bits::new()
        .floats(
            metrics
                .iter()
                .flat_map(|m| [m.error, m.stretch_u, m.stretch_v, m.yarn_angle]),
        )
        .floats(solver.objective_history())
        .line("face metrics, objective history");

    let mut grain = Constraints::new();
    grain.set_grain([1.0, 0.0, 0.0], None);
    let mut solver = Solver::new(piece, &grain, &options).expect("valid");
    solver.flatten().expect("flattens along the grain");
    Bits::new()
        .floats(solver.uv().iter().flatten())
        .line("grain flatten uv");

    let lines = isolines::isolines(piece, &uv, Axis::U, 0.05, 0.0).expect("isolines");
    Bits::new()
        .floats(lines.iter().flat_map(|l| l.uv.iter().flatten()))
        .floats(lines.iter().flat_map(|l| l.xyz.iter().flatten()))
        .line("u-isolines");

    let obj = weft::io::obj::to_obj_string(piece, &uv).expect("an OBJ");
    let mut text = Bits::new();
    for chunk in obj.as_bytes().chunks(8) {
        let mut word = [0u8; 8];
        word[..chunk.len()].copy_from_slice(chunk);
        text.word(u64::from_le_bytes(word));
    }
    text.line("OBJ text");
    // 1.5 MB: read by two threads side by side in the parallel build, one after the other
    // in the serial one.
    let read = weft::io::read_obj_str(&obj).expect("reads back");
    Bits::new()
        .floats(read.positions().iter().flatten())
        .line("OBJ read back");

    let deform = DeformerOptions {
        gravity: [0.0, 0.0, -9.81],
        max_iterations: 4,
        ..DeformerOptions::default()
    };
    let mut deformer = Deformer::new(piece, &uv, &deform).expect("a deformer");
    deformer
        .set_handles(&[(0, piece.positions()[0])])
        .expect("a handle");
    deformer.add_collider(Collider::plane([0.0, 0.0, -0.5], [0.0, 0.0, 1.0]).expect("plane"));
    deformer.step(4).expect("deforms");
    Bits::new()
        .floats(deformer.positions().iter().flatten())
        .floats(deformer.face_stretch().iter().flatten())
        .line("deformer positions, stretch");

    // Two pieces sewn side by side (the garment solver runs the pieces in parallel).
    let (nx, ny) = (16, 24);
    let column =
        |i: usize| -> Vec<u32> { (0..=ny).map(|j| generate::grid_index(nx, i, j)).collect() };
    let [front, back] = generate::bodice_tube(nx, ny);
    let mut garment = Garment::new();
    let y = Some(Grain {
        direction: [0.0, 1.0, 0.0],
        at_vertex: None,
    });
    garment.add_piece("front", front, y);
    garment.add_piece("back", back, y);
    garment.add_seam((0, &column(nx)), (1, &column(0)), false);
    garment.add_seam((1, &column(nx)), (0, &column(0)), false);
    let solution = garment
        .solve(&GarmentOptions {
            max_iterations: 20,
            ..GarmentOptions::default()
        })
        .expect("the garment solves");
    Bits::new()
        .floats(solution.pieces.iter().flat_map(|p| p.uv.iter().flatten()))
        .floats(&solution.objective_history)
        .line("garment uv");

    // To stderr, for scripts/serial-bits.sh: these differ between the builds by design.
    eprintln!("weft::threads() = {}", weft::threads());
    if let Ok(tasks) = std::fs::read_dir("/proc/self/task") {
        eprintln!("threads in this process = {}", tasks.count());
    }
}
