//! Builds `target/fmu/RingPack.fmu` in one command:
//! `cargo run -p fmu-build --release`.
//!
//! 1. the cdylib, linked against glibc 2.17 (`cargo zigbuild --release -p ringpack --lib
//!    --target x86_64-unknown-linux-gnu.2.17`, with `cargo-zigbuild` and `ziglang` from
//!    PyPI, which `scripts/python-env.sh` installs into the project's venv), so that it
//!    loads on any x86-64 Linux from RHEL 7 and Ubuntu 14.04 on; where `cargo-zigbuild` is
//!    not on the PATH, `cargo build --release -p ringpack --lib` against the host's glibc,
//!    with a warning (the test suite checks the shipped binary's glibc symbols),
//! 2. regenerates `modelDescription/modelDescription.xml` from the variable table,
//! 3. writes `documentation/index.html` (`ringpack::documentation`: the variable table, the
//!    integrator, how to drive the inputs, the README's scope sections, and a plot of a
//!    settled reference cycle computed here with the model core), also to
//!    `target/fmu/index.html` for a look without unzipping,
//! 4. zips `modelDescription.xml`, `binaries/linux64/RingPack.so` and the documentation.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use ringpack::documentation;
use ringpack::model_description::{model_description, MODEL_IDENTIFIER};

fn main() {
    if let Err(error) = run() {
        eprintln!("fmu-build: {error}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("fmu-build sits in the workspace").to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let library = build_library(&root, &target)?;
    let binary = std::fs::read(&library).map_err(|error| format!("cannot read {}: {error}", library.display()))?;

    let (xml, guid) = model_description();
    let checked_in = root.join("modelDescription").join("modelDescription.xml");
    std::fs::create_dir_all(checked_in.parent().unwrap()).map_err(|e| e.to_string())?;
    std::fs::write(&checked_in, xml).map_err(|error| format!("cannot write {}: {error}", checked_in.display()))?;

    let documentation = documentation_page(guid)?;

    let output_directory = target.join("fmu");
    std::fs::create_dir_all(&output_directory).map_err(|e| e.to_string())?;
    let fmu_path = output_directory.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let file =
        std::fs::File::create(&fmu_path).map_err(|error| format!("cannot create {}: {error}", fmu_path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let mut add = |name: &str, bytes: &[u8]| -> Result<(), String> {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())
    };
    add("modelDescription.xml", xml.as_bytes())?;
    add(&format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &binary)?;
    add("documentation/index.html", documentation.as_bytes())?;
    zip.add_directory("resources/", options).map_err(|e| e.to_string())?;
    zip.finish().map_err(|e| e.to_string())?;
    let page = output_directory.join("index.html");
    std::fs::write(&page, &documentation).map_err(|error| format!("cannot write {}: {error}", page.display()))?;
    println!("wrote {} (GUID {guid})", fmu_path.display());
    println!("wrote {}", checked_in.display());
    Ok(())
}

/// The target whose glibc the shipped library is linked against: manylinux2014's floor.
const PORTABLE_TARGET: &str = "x86_64-unknown-linux-gnu.2.17";

/// Build the cdylib and return its path: portable with `cargo-zigbuild`, else native.
fn build_library(root: &Path, target: &Path) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let zigbuild = Command::new("cargo-zigbuild").arg("--version").output().is_ok_and(|output| output.status.success());
    let (arguments, library) = if zigbuild {
        (
            vec!["zigbuild", "--release", "-p", "ringpack", "--lib", "--target", PORTABLE_TARGET],
            target.join("x86_64-unknown-linux-gnu").join("release").join("libringpack.so"),
        )
    } else {
        eprintln!(
            "fmu-build: warning: cargo-zigbuild is not on the PATH, so the library is linked against \
             this machine's glibc and will not load on older ones; scripts/reference.sh and \
             scripts/test.sh install it (with ziglang) into .venv"
        );
        (vec!["build", "--release", "-p", "ringpack", "--lib"], target.join("release").join("libringpack.so"))
    };
    let status = Command::new(cargo)
        .args(&arguments)
        .current_dir(root)
        .status()
        .map_err(|error| format!("cannot run cargo: {error}"))?;
    if !status.success() {
        return Err(format!("`cargo {}` of the ringpack cdylib failed", arguments.join(" ")));
    }
    Ok(library)
}

/// The page, with the settled cycle checked in as `examples/figures/settled_cycle.csv`.
fn documentation_page(guid: &str) -> Result<String, String> {
    // The checked-in settled cycle: packaging runs no simulation.
    let cycle = documentation::SettledCycle::from_csv(documentation::CHECKED_IN_CYCLE)?;
    Ok(documentation::page(guid, &cycle))
}
