//! The STL reader (`weft::io::read_stl_bytes`, what `weft flatten x.stl` and
//! `Mesh::from_file` read through) on arbitrary bytes: never a panic; an error is
//! `InvalidMesh` with a message; a success satisfies `Mesh::new`'s guarantees and can be
//! validated.
//!
//! The first byte shapes the rest, so that both layouts are reached beyond their headers:
//! - 0: the bytes as they are;
//! - 1: binary STL: an 80-byte header (starting with `solid ` when the second byte is odd,
//!   as some exporters write it), the facet count (the true one, or off by the signed third
//!   byte) and 50-byte facets of small coordinates (`i8 / 4`, so welding finds shared
//!   corners);
//! - 2: binary STL with the facet bytes as given (any f32, NaN and infinities included);
//! - 3: ASCII STL of the same small facets, optionally followed by the rest as text.
//!
//! For the well-formed inputs of 1 and 3 (true count, nothing appended) the reader must
//! succeed with one triangle per facet whose corners are exactly the facet's coordinates.
#![no_main]

#[path = "common.rs"]
mod common;

use common::{check_read_error, check_read_mesh};
use libfuzzer_sys::fuzz_target;
use std::fmt::Write as _;

/// Facets of small coordinates from the bytes, 9 per facet, at most 64 facets.
fn small_facets(bytes: &[u8]) -> Vec<[[f32; 3]; 3]> {
    bytes
        .chunks_exact(9)
        .take(64)
        .map(|c| std::array::from_fn(|k| std::array::from_fn(|a| c[3 * k + a] as i8 as f32 / 4.0)))
        .collect()
}

fn binary(header_solid: bool, count: u32, facets: &[u8]) -> Vec<u8> {
    let mut out = vec![0u8; 80];
    if header_solid {
        out[..6].copy_from_slice(b"solid ");
    }
    out.extend_from_slice(&count.to_le_bytes());
    out.extend_from_slice(facets);
    out
}

fn facet_bytes(facets: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut out = Vec::with_capacity(50 * facets.len());
    for f in facets {
        out.extend_from_slice(&[0u8; 12]); // normal
        for c in f.iter().flatten() {
            out.extend_from_slice(&c.to_le_bytes());
        }
        out.extend_from_slice(&[0u8; 2]); // attribute byte count
    }
    out
}

fn ascii(facets: &[[[f32; 3]; 3]]) -> String {
    let mut s = String::from("solid fuzz\n");
    for f in facets {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for c in f {
            let _ = writeln!(s, "      vertex {} {} {}", c[0], c[1], c[2]);
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid fuzz\n");
    s
}

/// The reader's answer on `bytes`; with `expected` facets, it must be exactly those.
fn check(bytes: &[u8], expected: Option<&[[[f32; 3]; 3]]>) {
    match weft::io::read_stl_bytes(bytes) {
        Ok(m) => {
            check_read_mesh(&m);
            if let Some(facets) = expected {
                assert_eq!(m.triangle_count(), facets.len(), "one triangle per facet");
                for (t, f) in m.triangles().iter().zip(facets) {
                    for (&v, c) in t.iter().zip(f) {
                        assert_eq!(
                            m.positions()[v as usize],
                            c.map(f64::from),
                            "a corner moved"
                        );
                    }
                }
            }
        }
        Err(e) => {
            check_read_error(&e);
            if let Some(facets) = expected {
                assert!(facets.is_empty(), "well-formed STL refused: {e:?}");
            }
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let (mode, rest) = match data.split_first() {
        Some((&m, rest)) => (m % 4, rest),
        None => return check(data, None),
    };
    let byte = |i: usize| rest.get(i).copied().unwrap_or(0);
    let body = rest.get(2..).unwrap_or(&[]);
    match mode {
        0 => check(rest, None),
        1 => {
            let facets = small_facets(body);
            let delta = byte(1) as i8 as i64;
            let count = (facets.len() as i64 + delta).clamp(0, u32::MAX as i64) as u32;
            let stl = binary(byte(0) & 1 == 1, count, &facet_bytes(&facets));
            check(&stl, (delta == 0).then_some(&facets[..]));
        }
        2 => {
            let count = (body.len() / 50) as u32;
            check(&binary(byte(0) & 1 == 1, count, body), None);
        }
        _ => {
            let facets = small_facets(body);
            let mut text = ascii(&facets);
            let appended = byte(0) & 1 == 1;
            if appended {
                text.push_str(&String::from_utf8_lossy(body));
            }
            check(text.as_bytes(), (!appended).then_some(&facets[..]));
        }
    }
});
