//! The handles file of `weft deform --handles`: one handle per line, `vertex x y z`, where
//! vertex is the 0-based index of a mesh vertex and x y z its target position; blank lines
//! and lines starting with `#` are ignored.

use crate::error::{Error, Result};

/// Parses handles text (see the module docs) into `(vertex, target)` pairs in file order,
/// for [`crate::Deformer::set_handles`], which checks them against the mesh (vertex in
/// range and used by a face, finite target, no vertex twice). `InvalidArgument` naming the
/// 1-based line for a line that is not four values, a bad index or a bad number.
pub fn parse_handles(text: &str) -> Result<Vec<(u32, [f64; 3])>> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |what: &str| {
            Error::invalid_argument(format!(
                "line {}: {what} (expected `vertex x y z`, vertex 0-based)",
                i + 1
            ))
        };
        let tokens: Vec<&str> = line.split_whitespace().collect();
        if tokens.len() != 4 {
            return Err(bad(&format!("{} values", tokens.len())));
        }
        let v: u32 = tokens[0]
            .parse()
            .map_err(|_| bad(&format!("'{}' is not a vertex index", tokens[0])))?;
        let mut p = [0.0; 3];
        for (c, t) in p.iter_mut().zip(&tokens[1..]) {
            *c = t
                .parse()
                .map_err(|_| bad(&format!("'{t}' is not a number")))?;
        }
        out.push((v, p));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handles_parse_in_file_order_and_errors_name_the_line() {
        let h = parse_handles("# pins\n3 0 0.5 1\n\n  0 1e3 -2 0  \n").unwrap();
        assert_eq!(h, vec![(3, [0.0, 0.5, 1.0]), (0, [1e3, -2.0, 0.0])]);
        assert_eq!(parse_handles("").unwrap(), vec![]);
        let e = parse_handles("0 0 0 0\n1 0 0\n").unwrap_err();
        assert_eq!(
            e.message,
            "line 2: 3 values (expected `vertex x y z`, vertex 0-based)"
        );
        let e = parse_handles("\n\n-1 0 0 0\n").unwrap_err();
        assert!(e.message.starts_with("line 3: '-1' is not a vertex index"));
        let e = parse_handles("2 0 zero 0\n").unwrap_err();
        assert!(e.message.starts_with("line 1: 'zero' is not a number"));
    }
}
