//! The STL reader, ASCII and binary: facets become triangles in file order; corners with
//! equal coordinates (0 and -0 alike) are welded into one vertex, numbered and placed as at
//! its first appearance. A binary STL must be 84 + 50·n bytes long (a header count above n
//! is refused, one below n is overruled); an ASCII STL must end with `endsolid`.

use crate::error::{Error, Result};
use crate::io::text::{
    decode_text, parse_error, prefix_path, read_bytes, shorten, without_bom, BOM, STL_TEXT,
};
use crate::mesh::Mesh;
use std::collections::HashMap;
use std::path::Path;

/// Reads an STL file, ASCII or binary (see the module docs for welding and counts). STL
/// stores single-precision coordinates; they are widened exactly to f64.
pub fn read_stl(path: &Path) -> Result<Mesh> {
    let bytes = read_bytes(path)?;
    read_stl_bytes(&bytes).map_err(|e| prefix_path(e, path))
}

/// [`read_stl`] from the file's bytes.
pub fn read_stl_bytes(bytes: &[u8]) -> Result<Mesh> {
    let mut weld = Welder::default();
    if is_ascii_stl(bytes) {
        read_ascii_stl(&decode_text(bytes, &STL_TEXT)?, &mut weld)?;
    } else {
        read_binary_stl(bytes, &mut weld)?;
    }
    Mesh::new(weld.positions, weld.triangles)
}

/// Binary STL: an 80-byte header, the facet count (u32, little-endian), then 50 bytes per
/// facet: the normal, three corners (f32 x, y, z each, little-endian), 2 attribute bytes.
const STL_HEADER: usize = 84;
const STL_FACET: usize = 50;

/// Facets to an indexed mesh (see the module docs).
#[derive(Default)]
struct Welder {
    index: HashMap<[u32; 3], u32>,
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

impl Welder {
    fn push(&mut self, corners: [[f32; 3]; 3]) -> Result<()> {
        // Vertex ids stay below 3 #F, which this keeps within u32.
        if self.triangles.len() >= (u32::MAX / 3) as usize {
            return Err(Error::invalid_mesh(format!(
                "the mesh is too large (more than {} triangles)",
                self.triangles.len()
            )));
        }
        let triangle = corners.map(|c| {
            // Adding +0 turns -0 into 0: one point, one key. The vertex keeps the
            // coordinates of its first appearance.
            let key = c.map(|x| (x + 0.0).to_bits());
            let next = self.positions.len() as u32;
            *self.index.entry(key).or_insert_with(|| {
                self.positions.push(c.map(f64::from));
                next
            })
        });
        self.triangles.push(triangle);
        Ok(())
    }
}

/// The header's facet count and the whole facets after it.
fn binary_stl_counts(bytes: &[u8]) -> Option<(u64, u64)> {
    let count = bytes.get(80..STL_HEADER)?;
    let claimed = u32::from_le_bytes([count[0], count[1], count[2], count[3]]);
    let held = (bytes.len() - STL_HEADER) / STL_FACET;
    Some((u64::from(claimed), held as u64))
}

/// ASCII when the file begins (after a byte-order mark and blanks) with the word `solid` and
/// has no NUL byte among its first 84. A binary header may begin with `solid` too, but below
/// 2^24 facets the high byte of its count is NUL; and a file whose size is exactly what its
/// count gives is binary whatever its header says.
fn is_ascii_stl(bytes: &[u8]) -> bool {
    let exact = binary_stl_counts(bytes).is_some_and(|(claimed, held)| {
        claimed > 0 && claimed == held && (bytes.len() - STL_HEADER) % STL_FACET == 0
    });
    let text = bytes.strip_prefix(BOM.as_bytes()).unwrap_or(bytes);
    let start = text
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(text.len());
    let solid = text[start..].starts_with(b"solid")
        && text
            .get(start + 5)
            .map_or(true, |b| b.is_ascii_whitespace());
    !exact && solid && !bytes[..bytes.len().min(STL_HEADER)].contains(&0)
}

fn read_binary_stl(bytes: &[u8], weld: &mut Welder) -> Result<()> {
    let size = bytes.len();
    let Some((claimed, held)) = binary_stl_counts(bytes) else {
        return Err(Error::invalid_mesh(format!(
            "STL of {size} bytes: not ASCII (which begins with 'solid') and shorter than the \
             84-byte header of a binary STL"
        )));
    };
    let claimed_size = STL_HEADER as u64 + STL_FACET as u64 * claimed;
    let partial = (size - STL_HEADER) % STL_FACET;
    if partial != 0 {
        return Err(Error::invalid_mesh(format!(
            "binary STL of {size} bytes, not 84 + 50·n: {held} whole facets and {partial} bytes \
             of another (truncated?); the header claims {claimed} facets ({claimed_size} bytes)"
        )));
    }
    if claimed > held {
        return Err(Error::invalid_mesh(format!(
            "binary STL: the header claims {claimed} facets ({claimed_size} bytes), but the file \
             ({size} bytes) holds {held} (truncated?)"
        )));
    }
    for (k, facet) in bytes[STL_HEADER..].chunks_exact(STL_FACET).enumerate() {
        let mut c = [0f32; 9];
        for (x, b) in c.iter_mut().zip(facet[12..48].chunks_exact(4)) {
            *x = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        }
        if let Some(x) = c.iter().find(|x| !x.is_finite()) {
            return Err(Error::invalid_mesh(format!(
                "binary STL: facet {k} has a coordinate that is not finite ({x})"
            ))
            .at_face(k as u32));
        }
        weld.push([[c[0], c[1], c[2]], [c[3], c[4], c[5]], [c[6], c[7], c[8]]])?;
    }
    Ok(())
}

/// The non-blank lines of an ASCII STL as words, and the number of the last one taken.
struct StlLines<'a> {
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    line: usize,
}

impl<'a> StlLines<'a> {
    fn next(&mut self) -> Option<Vec<&'a str>> {
        for (i, raw) in self.lines.by_ref() {
            let words: Vec<&str> = raw.split_whitespace().collect();
            if !words.is_empty() {
                self.line = i + 1;
                return Some(words);
            }
        }
        None
    }

    /// The next line, which must begin with the words of `statement`; the words after them.
    fn expect(&mut self, statement: &str, facet: usize) -> Result<Vec<&'a str>> {
        let Some(words) = self.next() else {
            return Err(parse_error(
                self.line.max(1),
                format!(
                    "the file ends inside facet {facet}, where '{statement}' was expected \
                     (truncated?)"
                ),
            ));
        };
        let want: Vec<&str> = statement.split_whitespace().collect();
        if !words.starts_with(&want) {
            return Err(parse_error(
                self.line,
                format!(
                    "expected '{statement}' in facet {facet}, found '{}'",
                    shorten(&words.join(" "))
                ),
            ));
        }
        Ok(words[want.len()..].to_vec())
    }

    /// The next line, which must be exactly `statement`.
    fn expect_only(&mut self, statement: &str, facet: usize) -> Result<()> {
        let rest = self.expect(statement, facet)?;
        match rest.first() {
            None => Ok(()),
            Some(w) => Err(parse_error(
                self.line,
                format!("'{}' after '{statement}' in facet {facet}", shorten(w)),
            )),
        }
    }

    /// `n` numbers, the words of a `what` statement in facet `facet`.
    fn numbers<const N: usize>(
        &self,
        words: &[&str],
        what: &str,
        facet: usize,
    ) -> Result<[f32; N]> {
        if words.len() != N {
            return Err(parse_error(
                self.line,
                format!(
                    "'{what}' needs {N} numbers, found {} (facet {facet})",
                    words.len()
                ),
            ));
        }
        let mut out = [0f32; N];
        for (x, w) in out.iter_mut().zip(words) {
            *x = w.parse().map_err(|_| {
                parse_error(
                    self.line,
                    format!("'{what}': '{}' is not a number (facet {facet})", shorten(w)),
                )
            })?;
        }
        Ok(out)
    }
}

/// `solid NAME`, then facets (`facet normal` n n n, `outer loop`, three `vertex` x y z,
/// `endloop`, `endfacet`), then `endsolid NAME`; further `solid` blocks may follow.
fn read_ascii_stl(text: &str, weld: &mut Welder) -> Result<()> {
    let mut lines = StlLines {
        lines: without_bom(text).lines().enumerate(),
        line: 0,
    };
    // The `solid` line (`is_ascii_stl` checked it); names are ignored.
    lines.next();
    let mut facets = 0;
    loop {
        let Some(words) = lines.next() else {
            return Err(parse_error(
                lines.line.max(1),
                format!("the file ends after {facets} facets without 'endsolid' (truncated?)"),
            ));
        };
        match words[0] {
            "facet" => {
                weld.push(read_stl_facet(&mut lines, &words, facets)?)?;
                facets += 1;
            }
            "endsolid" => match lines.next() {
                None => return Ok(()),
                Some(next) if next[0] == "solid" => {}
                Some(next) => {
                    return Err(parse_error(
                        lines.line,
                        format!(
                            "expected 'solid' or the end of the file after 'endsolid', found \
                             '{}'",
                            shorten(next[0])
                        ),
                    ))
                }
            },
            other => {
                return Err(parse_error(
                    lines.line,
                    format!(
                        "expected 'facet' or 'endsolid' (after {facets} facets), found '{}'",
                        shorten(other)
                    ),
                ))
            }
        }
    }
}

fn read_stl_facet(lines: &mut StlLines, header: &[&str], k: usize) -> Result<[[f32; 3]; 3]> {
    if header.get(1) != Some(&"normal") {
        return Err(parse_error(
            lines.line,
            format!(
                "expected 'facet normal' (facet {k}), found '{}'",
                shorten(&header.join(" "))
            ),
        ));
    }
    // The normal is not used, but must be there.
    lines.numbers::<3>(&header[2..], "facet normal", k)?;
    lines.expect_only("outer loop", k)?;
    let mut corners = [[0f32; 3]; 3];
    for corner in &mut corners {
        let words = lines.expect("vertex", k)?;
        *corner = lines.numbers(&words, "vertex", k)?;
        if let Some(x) = corner.iter().find(|x| !x.is_finite()) {
            return Err(parse_error(
                lines.line,
                format!("a vertex coordinate of facet {k} is not a finite f32 number ({x})"),
            ));
        }
    }
    lines.expect_only("endloop", k)?;
    lines.expect_only("endfacet", k)?;
    Ok(corners)
}
