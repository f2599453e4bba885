//! Writes (`--write`) or checks the bits of the short reference run that
//! `tests/bitwise_reference.rs` compares: the same numbers on every x86-64 host (issue 12,
//! item 8; `src/math.rs` says how). Without `--write` it prints the run and whether it
//! matches `tests/data/bitwise_reference.txt`.
//!
//! Run: `cargo run --release --example bitwise_reference [-- --write | --cycles N]`
//! (`--cycles`: a longer run to print, for comparing hosts by hand). Rewrite the file
//! only for an intended change of the model's numbers, and say so in the commit.

#[path = "../tests/bitwise/mod.rs"]
mod bitwise;

fn main() {
    let arguments: Vec<String> = std::env::args().collect();
    let write = arguments.iter().any(|a| a == "--write");
    let cycles = arguments
        .iter()
        .position(|a| a == "--cycles")
        .and_then(|i| arguments.get(i + 1))
        .map_or(bitwise::CYCLES, |n| n.parse().expect("--cycles N"));
    assert!(!write || cycles == bitwise::CYCLES, "the checked-in run has {} cycles", bitwise::CYCLES);
    let figures = bitwise::run(cycles);
    let text = bitwise::format(&figures);
    if write {
        std::fs::write(bitwise::DATA_FILE, &text).expect("write tests/data/bitwise_reference.txt");
        println!("wrote {}", bitwise::DATA_FILE);
        return;
    }
    print!("{text}");
    match std::fs::read_to_string(bitwise::DATA_FILE) {
        Ok(checked_in) if bitwise::parse(&checked_in) == figures => println!("matches {}", bitwise::DATA_FILE),
        Ok(_) => println!("DIFFERS from {}", bitwise::DATA_FILE),
        Err(e) => println!("no {}: {e}", bitwise::DATA_FILE),
    }
}
