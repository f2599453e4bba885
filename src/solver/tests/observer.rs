//! `advance_to_observing`: the observer sees every accepted step once, in order, and
//! nothing else, and the run it watches is bit for bit the run without it.

use nalgebra::{SVector, Vector1, Vector3};

use super::stiff_problems::{ProtheroRobinson, Robertson};
use super::{with, METHODS};
use crate::solver::{OdeSystem, Rosenbrock, SolverSettings, SolverState};

/// Runs `system` from `start` over `targets`, with an observer (returning what it saw:
/// each accepted step's time and solution) or without.
fn run<const NC: usize, const NQ: usize>(
    system: &impl OdeSystem<NC, NQ>,
    settings: SolverSettings,
    start: SolverState<NC, NQ>,
    targets: &[f64],
    observe: bool,
) -> (SolverState<NC, NQ>, Vec<(usize, SolverState<NC, NQ>)>) {
    let mut solver = Rosenbrock::new(settings);
    let mut state = start;
    let mut seen = Vec::new();
    for (k, &target) in targets.iter().enumerate() {
        if observe {
            solver.advance_to_observing(system, &mut state, target, |solution| seen.push((k, *solution))).unwrap();
        } else {
            solver.advance_to(system, &mut state, target).unwrap();
        }
    }
    (state, seen)
}

fn check<const NC: usize, const NQ: usize>(
    name: &str,
    system: &impl OdeSystem<NC, NQ>,
    settings: SolverSettings,
    start: SolverState<NC, NQ>,
    targets: &[f64],
) {
    let (plain, _) = run(system, settings, start, targets, false);
    let (observed, seen) = run(system, settings, start, targets, true);
    // Bit for bit: the solution, the proposed step and every counter.
    assert_eq!(format!("{plain:?}"), format!("{observed:?}"), "{name}");
    let statistics = observed.statistics;
    // Rejected steps happen here, and are not shown.
    assert!(statistics.rejected_steps > 0, "{name}: {statistics:?}");
    assert_eq!(seen.len() as u64, statistics.accepted_steps, "{name}");
    // In order, each with the counters of its own acceptance, each call's last on its target.
    for (n, pair) in seen.windows(2).enumerate() {
        assert!(pair[1].1.time > pair[0].1.time, "{name}: step {n}");
        assert_eq!(pair[1].1.statistics.accepted_steps, pair[0].1.statistics.accepted_steps + 1, "{name}");
    }
    for (k, &target) in targets.iter().enumerate() {
        let last = seen.iter().rev().find(|(call, _)| *call == k).expect("every call takes steps");
        assert_eq!(last.1.time, target, "{name}: call {k}");
    }
    assert_eq!(format!("{:?}", seen.last().unwrap().1), format!("{observed:?}"), "{name}");
}

#[test]
fn the_observer_sees_every_accepted_step_and_changes_nothing() {
    for method in METHODS {
        let settings = SolverSettings { relative_tolerance: 1e-6, absolute_tolerance_factor: 1e-6, ..with(method) };
        check(
            &format!("Robertson, {method:?}"),
            &Robertson,
            SolverSettings { max_step: 10.0, ..settings },
            SolverState::new(0.0, Vector3::new(1.0, 0.0, 0.0), SVector::zeros()),
            &[0.4, 4.0, 40.0],
        );
        check(
            &format!("Prothero-Robinson, {method:?}"),
            &ProtheroRobinson { lambda: -1e6 },
            SolverSettings { max_step: 1.0, jacobian_max_age: 8, ..settings },
            SolverState::new(0.0, Vector1::new(0.0), Vector1::new(0.0)),
            &[1.0, 2.0, 3.0],
        );
    }
}
