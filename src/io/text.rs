//! What the text readers share: reading a file, decoding its bytes (the byte-order mark,
//! bytes that are not UTF-8 where a reader drops the text anyway) and errors naming the
//! file and the line.

use crate::error::{Error, Result};
use std::borrow::Cow;
use std::path::Path;

pub(super) fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| Error::io(format!("cannot read {}: {e}", path.display())))
}

/// The decoded text of the file at `path` handed to `parse`; errors name the file.
pub(super) fn read_file<T>(
    path: &Path,
    free: &FreeText,
    parse: impl FnOnce(&str) -> Result<T>,
) -> Result<T> {
    let bytes = read_bytes(path)?;
    decode_text(&bytes, free)
        .and_then(|text| parse(&text))
        .map_err(|e| prefix_path(e, path))
}

pub(super) const BOM: &str = "\u{feff}";

/// Text without the byte-order mark some editors (Notepad) and exporters put first: it is no
/// blank to `split_whitespace`, so it would hide the first statement.
pub(super) fn without_bom(text: &str) -> &str {
    text.strip_prefix(BOM).unwrap_or(text)
}

/// The parts of a text format's lines that its reader drops, where bytes that are not
/// UTF-8 do no harm.
pub(super) struct FreeText {
    /// `#` starts a comment.
    comments: bool,
    /// Lines whose first word is one of these carry a name.
    name_lines: &'static [&'static str],
    /// The above in words, for the error.
    described: &'static str,
}

pub(super) const OBJ_TEXT: FreeText = FreeText {
    comments: true,
    name_lines: &["o", "g", "s", "usemtl", "mtllib"],
    described: "comments and o/g/s/usemtl/mtllib names",
};
pub(super) const OFF_TEXT: FreeText = FreeText {
    comments: true,
    name_lines: &[],
    described: "comments",
};
pub(super) const STL_TEXT: FreeText = FreeText {
    comments: false,
    name_lines: &["solid", "endsolid"],
    described: "the solid name",
};

impl FreeText {
    /// Where the dropped part of `line` begins (its length when none is).
    pub(super) fn start(&self, line: &[u8]) -> usize {
        let comment = self
            .comments
            .then(|| line.iter().position(|&b| b == b'#'))
            .flatten();
        let first = line
            .iter()
            .position(|b| !b.is_ascii_whitespace())
            .unwrap_or(line.len());
        let end = line[first..]
            .iter()
            .position(u8::is_ascii_whitespace)
            .map_or(line.len(), |k| first + k);
        let word = &line[first..end];
        let name = self
            .name_lines
            .iter()
            .any(|key| key.as_bytes() == word)
            .then_some(end);
        comment.into_iter().chain(name).min().unwrap_or(line.len())
    }
}

/// A text file's bytes as text without its byte-order mark. Bytes that are not UTF-8 are
/// replaced (by U+FFFD) where `free` allows them, and an error naming the line elsewhere.
pub(super) fn decode_text<'a>(bytes: &'a [u8], free: &FreeText) -> Result<Cow<'a, str>> {
    let bytes = bytes.strip_prefix(BOM.as_bytes()).unwrap_or(bytes);
    if let Ok(text) = std::str::from_utf8(bytes) {
        return Ok(Cow::Borrowed(text));
    }
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        if let Err(e) = std::str::from_utf8(line) {
            if e.valid_up_to() < free.start(line) {
                return Err(parse_error(
                    i + 1,
                    format!(
                        "not valid UTF-8 text (other bytes are accepted only in {}; not a mesh \
                         file?)",
                        free.described
                    ),
                ));
            }
        }
    }
    Ok(String::from_utf8_lossy(bytes))
}

pub(super) fn prefix_path(mut e: Error, path: &Path) -> Error {
    e.message = format!("{}: {}", path.display(), e.message);
    e
}

pub(super) fn parse_error(line: usize, what: impl std::fmt::Display) -> Error {
    Error::invalid_mesh(format!("line {line}: {what}"))
}

/// Adds the line of the offending vertex to an error from `Mesh::new`.
pub(super) fn with_vertex_line(mut e: Error, vertex_lines: &[usize]) -> Error {
    if let Some(&line) = e.vertex.and_then(|v| vertex_lines.get(v as usize)) {
        e.message = format!("line {line}: {}", e.message);
    }
    e
}

/// The line up to its first `#`. A byte loop: the lines are short, and the `memchr`
/// searcher behind `str::split(char)` was among the largest costs of the first pass.
pub(super) fn strip_comment(raw: &str) -> &str {
    match raw.bytes().position(|b| b == b'#') {
        Some(k) => &raw[..k],
        None => raw,
    }
}

/// At most the first 20 characters of `w`, for an error message.
pub(super) fn shorten(w: &str) -> String {
    w.chars().take(20).collect()
}
