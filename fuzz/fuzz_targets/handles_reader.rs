//! The handles file of `weft deform --handles` (`weft::deform::parse_handles`, as
//! the command reads it) on arbitrary text, and the parsed handles through
//! `Deformer::set_handles` and a few iterations on a small flat piece: never a panic; a
//! parse error is `InvalidArgument` naming a line that exists; `set_handles` refuses with
//! `InvalidArgument` naming the vertex, or accepts, and then an iteration either fails
//! (`SolveFailed` / `InvalidArgument`, with a message) or leaves every vertex finite and
//! every handle exactly on its target.
//!
//! The first byte picks the piece (an n × n grid of the unit square, n = 1…4, vertex
//! j·(n + 1) + i, uv = its xy) and the number of iterations (1…4); the rest is the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use weft::{Deformer, DeformerOptions, ErrorKind};

fuzz_target!(|data: &[u8]| {
    let Some((&choice, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let handles = match weft::deform::parse_handles(&text) {
        Ok(h) => h,
        Err(e) => {
            assert_eq!(e.kind, ErrorKind::InvalidArgument, "{e:?}");
            let n: usize = e
                .message
                .strip_prefix("line ")
                .and_then(|m| m.split(':').next())
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| panic!("no line in {e:?}"));
            assert!((1..=text.lines().count()).contains(&n), "{e:?}");
            return;
        }
    };
    let n = 1 + (choice % 4) as usize;
    let (mesh, uv) = weft::generate::plane(n, n, 1.0, 1.0);
    let options = DeformerOptions {
        max_iterations: 1 + (choice >> 2) as u32 % 4,
        ..DeformerOptions::default()
    };
    let mut d = Deformer::new(&mesh, &uv, &options).expect("a flat grid deforms");
    if let Err(e) = d.set_handles(&handles) {
        assert_eq!(e.kind, ErrorKind::InvalidArgument, "{e:?}");
        let v = e.vertex.expect("a refused handle names its vertex");
        assert!(e.message.contains(&format!("vertex {v}")), "{e:?}");
        return;
    }
    assert_eq!(d.handles(), &handles[..]);
    match d.deform() {
        Ok(_) => {
            for (v, p) in d.positions().iter().enumerate() {
                assert!(p.iter().all(|c| c.is_finite()), "vertex {v} at {p:?}");
            }
            for &(v, target) in &handles {
                assert_eq!(
                    d.positions()[v as usize],
                    target,
                    "handle {v} off its target"
                );
            }
        }
        Err(e) => {
            assert!(
                matches!(e.kind, ErrorKind::SolveFailed | ErrorKind::InvalidArgument),
                "{e:?}"
            );
            assert!(!e.message.is_empty());
        }
    }
});
