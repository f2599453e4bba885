//! The rooms and the one direction between them (ARCHITECTURE.md): the physics knows
//! neither the integrator nor the driver nor the shell; the integrator knows no physics.
//! A `use` across a forbidden seam fails here, with the file and line.

use std::path::Path;

/// Every non-comment line of the `.rs` files under `dir` that names one of `forbidden`.
fn crossings(dir: &str, forbidden: &[&str]) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut found = Vec::new();
    let mut stack = vec![root];
    while let Some(path) = stack.pop() {
        for entry in std::fs::read_dir(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())) {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            for (number, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                for name in forbidden {
                    if code.contains(name) {
                        found.push(format!("{}:{}: {}", path.display(), number + 1, line.trim()));
                    }
                }
            }
        }
    }
    found
}

#[test]
fn the_model_imports_neither_the_solver_nor_the_driver_nor_the_shell() {
    let found = crossings(
        "src/model",
        &["crate::solver", "crate::cosim", "crate::fmi2", "crate::variables", "crate::documentation"],
    );
    assert!(found.is_empty(), "the physics reaches out of its room:\n{}", found.join("\n"));
}

#[test]
fn the_solver_knows_no_physics_driver_or_shell() {
    let found = crossings("src/solver", &["crate::model", "crate::cosim", "crate::fmi2", "crate::variables"]);
    assert!(found.is_empty(), "the solver reaches out of its room:\n{}", found.join("\n"));
}

#[test]
fn the_driver_knows_no_shell() {
    let found = crossings("src/cosim", &["crate::fmi2", "crate::variables", "crate::documentation"]);
    assert!(found.is_empty(), "the driver reaches into the shell:\n{}", found.join("\n"));
}

#[test]
fn the_matcher_sees_a_crossing_and_ignores_comments() {
    let directory = std::env::temp_dir().join(format!("ringpack-architecture-{}", std::process::id()));
    let source = directory.join("src/room");
    std::fs::create_dir_all(&source).unwrap();
    std::fs::write(source.join("a.rs"), "// crate::solver in a comment\nuse crate::solver::Rosenbrock;\n").unwrap();
    // An absolute path: `join` in `crossings` then takes it as it is.
    let found = crossings(source.to_str().unwrap(), &["crate::solver"]);
    std::fs::remove_dir_all(&directory).unwrap();
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(found[0].ends_with("use crate::solver::Rosenbrock;"), "{found:?}");
}
