//! The same bits on every machine (issue 12, item 8): a short reference run's figures
//! compared bit for bit (`f64::to_bits`) with `tests/data/bitwise_reference.txt`, written
//! by `cargo run --release --example bitwise_reference -- --write`. A failure here on a new
//! host means CPU-dependent arithmetic crept in (`tests/portable_arithmetic.rs`,
//! `src/math.rs`); after an intended change of the model's numbers, rewrite the file.
//!
//! The test runs in the test profile and the file is written in release: the comparison
//! also proves that the optimisation level does not change the bits (no fused
//! multiply-adds, no reassociation).

mod bitwise;

#[test]
fn a_short_reference_run_gives_the_checked_in_bits() {
    let expected = bitwise::parse(&std::fs::read_to_string(bitwise::DATA_FILE).expect("checked-in bits"));
    let actual = bitwise::run(bitwise::CYCLES);
    let names = |figures: &[(String, f64)]| figures.iter().map(|(name, _)| name.clone()).collect::<Vec<_>>();
    assert_eq!(names(&actual), names(&expected), "the run's figures changed: rewrite the file");
    let differing: Vec<String> = expected
        .iter()
        .zip(&actual)
        .filter(|((_, e), (_, a))| e.to_bits() != a.to_bits())
        .map(|((name, e), (_, a))| {
            format!(
                "{name}: checked in {e:e} ({:#018x}), now {a:e} ({:#018x}), relative {:.1e}",
                e.to_bits(),
                a.to_bits(),
                (a - e) / e
            )
        })
        .collect();
    assert!(
        differing.is_empty(),
        "{} of {} figures differ:\n{}",
        differing.len(),
        expected.len(),
        differing.join("\n")
    );
    assert!(actual[0].1 > 0.0 && actual[1].1 > actual[0].1, "blow-by must flow in both cycles");
}

#[test]
fn the_file_format_round_trips_every_bit() {
    let figures = vec![("a".to_string(), 0.1 + 0.2), ("b".to_string(), -1e-300), ("c".to_string(), 1.0 / 3.0)];
    assert_eq!(bitwise::parse(&bitwise::format(&figures)), figures);
}
