//! Writes the settled reference cycle that the FMU's documentation page plots
//! (`examples/figures/settled_cycle.csv`, read by `ringpack::documentation`), so that
//! packaging runs no simulation: `cargo run --release --example settled_cycle -- --write`.
//! Without `--write` it says whether the checked-in file is current.

use ringpack::documentation::{settled_cycle, CHECKED_IN_CYCLE, PLOT_CYCLES};

fn main() {
    let fresh = settled_cycle(PLOT_CYCLES).unwrap_or_else(|error| panic!("the reference run: {error}")).to_csv();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/figures/settled_cycle.csv");
    if std::env::args().any(|argument| argument == "--write") {
        std::fs::write(path, &fresh).unwrap_or_else(|error| panic!("{path}: {error}"));
        println!("wrote {path} (cycle {PLOT_CYCLES})");
    } else if fresh == CHECKED_IN_CYCLE {
        println!("{path} is current");
    } else {
        println!("{path} is stale: run with --write");
        std::process::exit(1);
    }
}
