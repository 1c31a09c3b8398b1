//! Every getter of include/weft.h (every function with a `capacity` parameter) follows the
//! one protocol of the header's preamble: its capacity parameter is named `capacity`, its
//! documentation names the `_count` function that returns the rows it writes (and that
//! function is in the header), and tests/c/test_getters.c, the walk with NULL/0, short, exact
//! and long buffers, calls it. A getter added without joining the walk fails here.

use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// One function declaration of the header: its name, parameter list and doc comment.
struct Declaration {
    name: String,
    params: Vec<String>,
    doc: String,
}

/// The function declarations of a cbindgen header: each `/** doc */` followed by a
/// declaration `... weft_name(params);`.
fn declarations(header: &str) -> Vec<Declaration> {
    let mut out = Vec::new();
    let mut rest = header;
    while let Some(start) = rest.find("/**") {
        let after = &rest[start + 3..];
        let Some(end) = after.find("*/") else { break };
        let doc = after[..end].to_string();
        let tail = &after[end + 2..];
        // The item the comment documents runs to the next ';' or '{' (struct, enum).
        let stop = tail.find([';', '{']).unwrap_or(tail.len());
        let item = &tail[..stop];
        rest = tail;
        if item.contains("/**") || item.contains('#') || !item.contains('(') {
            continue;
        }
        let open = item.find('(').unwrap();
        let Some(close) = item.rfind(')') else {
            continue;
        };
        let Some(name) = item[..open].split_whitespace().last() else {
            continue;
        };
        let name = name.trim_start_matches('*').to_string();
        if !name.starts_with("weft_") {
            continue;
        }
        let params = item[open + 1..close]
            .split(',')
            .map(|p| p.split_whitespace().collect::<Vec<_>>().join(" "))
            .collect();
        out.push(Declaration { name, params, doc });
    }
    out
}

/// The name of a C parameter declaration such as `const double *uv`.
fn param_name(param: &str) -> &str {
    param.rsplit([' ', '*']).next().unwrap_or(param)
}

/// The function named after "Count:" in a getter's documentation.
fn count_function(doc: &str) -> Option<String> {
    let text = doc.split("Count:").nth(1)?;
    let name: String = text
        .trim_start_matches(|c: char| c.is_whitespace() || c == '*' || c == '`')
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect();
    (!name.is_empty()).then_some(name)
}

#[test]
fn every_getter_follows_the_protocol_and_is_walked_by_the_c_test() {
    let header = std::fs::read_to_string(repo().join("include/weft.h")).unwrap();
    let walk = std::fs::read_to_string(repo().join("tests/c/test_getters.c")).unwrap();
    let decls = declarations(&header);
    assert!(
        decls.iter().any(|d| d.name == "weft_solver_new"),
        "the header parser found no declarations"
    );
    let names: Vec<&str> = decls.iter().map(|d| d.name.as_str()).collect();
    let mut getters = Vec::new();
    let mut problems = Vec::new();
    for d in &decls {
        for p in &d.params {
            let n = param_name(p);
            if n.ends_with("capacity") && n != "capacity" {
                problems.push(format!(
                    "{}: the capacity parameter `{n}` must be named `capacity`",
                    d.name
                ));
            }
        }
        if !d.params.iter().any(|p| param_name(p) == "capacity") {
            continue;
        }
        getters.push(d.name.as_str());
        match count_function(&d.doc) {
            None => problems.push(format!(
                "{}: its documentation names no `_count` function (\"Count: weft_..._count.\")",
                d.name
            )),
            Some(c) if !c.ends_with("_count") || !names.contains(&c.as_str()) => {
                problems.push(format!(
                    "{}: its count function `{c}` is not a `_count` function of the header",
                    d.name
                ))
            }
            Some(_) => {}
        }
        if !walk.contains(&format!("{}(", d.name)) {
            problems.push(format!(
                "{}: tests/c/test_getters.c does not call it (walk it with NULL/0, short, \
                 exact and long buffers)",
                d.name
            ));
        }
    }
    // The getters of 0.1.0 are all found (a parser that misses declarations would pass
    // vacuously).
    for known in [
        "weft_mesh_get_positions",
        "weft_solver_get_uv",
        "weft_solver_objective_history",
        "weft_net_edges",
        "weft_polylines_points_uv",
        "weft_cut_get_seams",
        "weft_cut_seam_report",
        "weft_deformer_face_stretch",
        "weft_garment_get_uv",
    ] {
        assert!(getters.contains(&known), "{known} not found as a getter");
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_parser_reads_a_declaration_its_doc_and_its_count() {
    let text = "/**\n * Copies.\n * Count: `weft_net_edge_count`.\n */\nenum weft_status \
                weft_net_edges(const struct weft_net *net,\n    uint32_t *out,\n    size_t \
                capacity);\n/** A struct. */\ntypedef struct x { int a; } x;\n";
    let d = declarations(text);
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].name, "weft_net_edges");
    assert_eq!(
        d[0].params
            .iter()
            .map(|p| param_name(p))
            .collect::<Vec<_>>(),
        ["net", "out", "capacity"]
    );
    assert_eq!(
        count_function(&d[0].doc).as_deref(),
        Some("weft_net_edge_count")
    );
}
