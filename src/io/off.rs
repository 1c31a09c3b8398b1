//! The OFF reader: optional `OFF` header, counts, vertices, polygons (fan-triangulated);
//! `#` comments. A file holding fewer or more vertices or faces than its header claims is
//! refused with both counts.

use crate::error::Result;
use crate::io::text::{
    parse_error, read_file, shorten, strip_comment, with_vertex_line, without_bom, OFF_TEXT,
};
use crate::mesh::Mesh;
use std::path::Path;

/// Reads an OFF file (optional `OFF` header, counts, vertices, polygons; `#` comments).
pub fn read_off(path: &Path) -> Result<Mesh> {
    read_file(path, &OFF_TEXT, read_off_str)
}

/// Reads OFF text; polygons are fan-triangulated, extra per-line values (colours) ignored.
pub fn read_off_str(text: &str) -> Result<Mesh> {
    let mut tokens = Tokens::new(without_bom(text));
    let (nv, nf) = read_off_header(&mut tokens)?;
    let (positions, vertex_lines) = read_off_vertices(&mut tokens, nv)?;
    let triangles = read_off_faces(&mut tokens, nf, nv)?;
    Mesh::new(positions, triangles).map_err(|e| with_vertex_line(e, &vertex_lines))
}

/// Whitespace tokens with their line numbers; `#` starts a comment.
struct Tokens<'a> {
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    current: std::str::SplitWhitespace<'a>,
    line: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Tokens<'a> {
        Tokens {
            lines: text.lines().enumerate(),
            current: "".split_whitespace(),
            line: 0,
        }
    }

    fn next_token(&mut self) -> Option<&'a str> {
        let t = self.peek()?;
        self.current.next();
        Some(t)
    }

    /// The next token without taking it.
    fn peek(&mut self) -> Option<&'a str> {
        loop {
            if let Some(t) = self.current.clone().next() {
                return Some(t);
            }
            let (i, raw) = self.lines.next()?;
            self.line = i + 1;
            self.current = strip_comment(raw).split_whitespace();
        }
    }

    /// Lines holding a token from here to the end (the current one included).
    fn lines_left(&mut self) -> usize {
        let current = usize::from(self.current.clone().next().is_some());
        let rest = (&mut self.lines)
            .filter(|(_, raw)| strip_comment(raw).split_whitespace().next().is_some())
            .count();
        current + rest
    }

    /// Drops what is left of the current line (colours, normals, the edge count).
    fn skip_line(&mut self) {
        self.current = "".split_whitespace();
    }

    /// The next token or an error saying what the truncated file lacks.
    fn expect(&mut self, what: &str) -> Result<&'a str> {
        self.next_token().ok_or_else(|| {
            parse_error(
                self.line.max(1),
                format!("the file ends where {what} was expected (truncated?)"),
            )
        })
    }

    fn number<T: std::str::FromStr>(&mut self, what: &str) -> Result<T> {
        let t = self.expect(what)?;
        t.parse().map_err(|_| {
            parse_error(
                self.line,
                format!("expected {what}, found '{}'", shorten(t)),
            )
        })
    }
}

fn read_off_header(tokens: &mut Tokens) -> Result<(usize, usize)> {
    let first = tokens.expect("the OFF header")?;
    let nv_token = if first.ends_with("OFF") {
        if first.contains('4') || first.starts_with('n') {
            return Err(parse_error(
                tokens.line,
                format!("unsupported OFF variant '{}'", shorten(first)),
            ));
        }
        tokens.expect("the vertex count")?
    } else {
        first
    };
    let nv: usize = nv_token.parse().map_err(|_| {
        parse_error(
            tokens.line,
            format!(
                "expected 'OFF' or the vertex count, found '{}'",
                shorten(nv_token)
            ),
        )
    })?;
    let nf: usize = tokens.number("the face count")?;
    if nv > u32::MAX as usize || nf > u32::MAX as usize {
        return Err(parse_error(
            tokens.line,
            format!("counts {nv} vertices / {nf} faces are too large"),
        ));
    }
    tokens.skip_line();
    Ok((nv, nf))
}

/// Positions and the line of each vertex; capacity is bounded by the text so a lying count
/// cannot allocate more than the file could hold.
fn read_off_vertices(tokens: &mut Tokens, nv: usize) -> Result<(Vec<[f64; 3]>, Vec<usize>)> {
    let mut positions = Vec::with_capacity(nv.min(1 << 20));
    let mut lines = Vec::with_capacity(nv.min(1 << 20));
    for v in 0..nv {
        if tokens.peek().is_none() {
            return Err(parse_error(
                tokens.line.max(1),
                format!(
                    "the file ends before vertex {v}: the header claims {nv} vertices, the file \
                     has {v} (truncated?)"
                ),
            ));
        }
        let what = format!("coordinate of vertex {v} (of {nv})");
        let p = [
            tokens.number(&what)?,
            tokens.number(&what)?,
            tokens.number(&what)?,
        ];
        positions.push(p);
        lines.push(tokens.line);
        tokens.skip_line();
    }
    Ok((positions, lines))
}

fn read_off_faces(tokens: &mut Tokens, nf: usize, nv: usize) -> Result<Vec<[u32; 3]>> {
    let mut triangles = Vec::with_capacity(nf.min(1 << 20));
    let mut corners = Vec::new();
    for f in 0..nf {
        if tokens.peek().is_none() {
            return Err(parse_error(
                tokens.line.max(1),
                format!(
                    "the file ends before face {f}: the header claims {nf} faces (and {nv} \
                     vertices), the file has {f} (truncated?)"
                ),
            ));
        }
        let n: usize = tokens.number(&format!("the corner count of face {f} (of {nf})"))?;
        if n < 3 {
            return Err(parse_error(
                tokens.line,
                format!("face {f} has {n} corners; at least 3 needed"),
            ));
        }
        corners.clear();
        for _ in 0..n {
            let i: usize = tokens.number(&format!("a vertex index of face {f}"))?;
            if i >= nv {
                return Err(parse_error(
                    tokens.line,
                    format!("face {f} refers to vertex {i}, but the file has {nv} vertices"),
                ));
            }
            corners.push(i as u32);
        }
        triangles.extend((1..n - 1).map(|k| [corners[0], corners[k], corners[k + 1]]));
        tokens.skip_line();
    }
    if tokens.peek().is_some() {
        let line = tokens.line;
        let found = nf + tokens.lines_left();
        return Err(parse_error(
            line,
            format!(
                "the header claims {nf} faces, but the file has {found} face lines: the rest \
                 would be ignored (is the header's count wrong?)"
            ),
        ));
    }
    Ok(triangles)
}
