//! The model and the solver take every transcendental function from `src/math.rs` (the
//! pure-Rust `libm`), never from the platform's C library, whose x86-64 variants are
//! chosen by CPU and differ in the last bit (issue 12, item 8; see `src/math.rs`). A
//! grep, because the compiler cannot tell `x.exp()` from `math::exp(x)`: both are `f64`.

use std::path::{Path, PathBuf};

/// Methods and associated functions of `f64` that call into the C library's libm (or, for
/// `mul_add`, into its `fma` when the target has no FMA instructions).
const PLATFORM_FUNCTIONS: &[&str] = &[
    "exp", "exp2", "exp_m1", "ln", "ln_1p", "log", "log2", "log10", "powf", "sin", "cos", "sin_cos", "tan", "asin",
    "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh", "cbrt", "hypot", "mul_add", "gamma",
    "ln_gamma",
];

/// Where the model's arithmetic lives: everything that feeds a simulated figure.
fn model_sources() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![root.join("reference.rs"), root.join("diagnostics.rs")];
    for directory in ["model", "solver"] {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(root.join(directory))
            .unwrap_or_else(|e| panic!("src/{directory}: {e}"))
            .map(|entry| entry.unwrap().path())
            .filter(|path| path.extension().is_some_and(|e| e == "rs"))
            .collect();
        entries.sort();
        files.extend(entries);
    }
    files
}

/// The code of a line without its `//` comment (the sources have no `//` inside strings
/// where these names matter).
fn code_of(line: &str) -> &str {
    line.find("//").map_or(line, |comment| &line[..comment])
}

/// Every `.name(` and `f64::name` of a platform function in `source`, as
/// `(line number, line)`.
fn platform_calls(source: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (number, line) in source.lines().enumerate() {
        let code = code_of(line);
        let calls = PLATFORM_FUNCTIONS.iter().any(|name| {
            let method = format!(".{name}(");
            let path = format!("f64::{name}");
            code.contains(&method)
                || code.match_indices(&path).any(|(at, _)| {
                    // `f64::sin` but not `f64::sinh` when looking for `sin`.
                    !code[at + path.len()..].starts_with(|c: char| c.is_alphanumeric() || c == '_')
                })
        });
        if calls {
            found.push((number + 1, line.trim().to_string()));
        }
    }
    found
}

#[test]
fn the_check_finds_platform_calls() {
    let calls = platform_calls(
        "let a = (x * 2.0).exp();\nlet b = math::exp(x); // not .ln() here\nlet c = angles.map(f64::sin);\n\
         let d = f64::sinh_like;\nlet e = y.sin_cos();\nlet f = a.mul_add(b, c);\nlet g = S::ln(gap);",
    );
    let lines: Vec<usize> = calls.iter().map(|(number, _)| *number).collect();
    assert_eq!(lines, vec![1, 3, 5, 6], "{calls:?}");
}

#[test]
fn the_model_and_the_solver_call_no_platform_transcendental_function() {
    let mut offences = Vec::new();
    let sources = model_sources();
    assert!(sources.len() > 10, "found only {sources:?}");
    for path in sources {
        let source = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for (number, line) in platform_calls(&source) {
            offences.push(format!("{}:{number}: {line}", path.display()));
        }
    }
    assert!(offences.is_empty(), "platform libm calls (use crate::math, see src/math.rs):\n{}", offences.join("\n"));
}
