//! The ring pack's paths through the solver's linear algebra, each run against another on
//! the chain (`chain.rs`): finite-difference, analytic and one-pass Jacobians give the same
//! run; the sparse pattern and the kinematic pairs change the algebra, not the solution.

use super::chain::{chain_difference, chain_error, run_chain, Analytic, Chain, FiniteDifferences, OnePass};
use super::METHODS;
use crate::solver::Method;

#[test]
fn analytic_one_pass_and_finite_difference_jacobians_give_the_same_run() {
    // The stiff chain (damping 2e3 on the last mass), adaptively at 1e-6, with a fresh
    // Jacobian every step: by finite differences (the path every other test system takes),
    // by `linearise`, and by `rhs_and_linearisation` (the ring pack's fresh-Jacobian path).
    // Measured: ROS2S 2155 accepted and 3 rejected steps on every path, the finite-difference
    // run 1.8e-9 from the analytic one (scaled), both 2.1e-6 from the exact solution;
    // ROS34PW2 202 and 1, 4.6e-11 apart, 8.2e-6 from it.
    for method in METHODS {
        let (differences, analytic, one_pass) = (FiniteDifferences::new(2e3), Analytic::new(2e3), OnePass::new(2e3));
        let by_differences = run_chain(&differences, method, Some(1e-6), 10, 1.0, 1);
        let by_linearise = run_chain(&analytic, method, Some(1e-6), 10, 1.0, 1);
        let by_one_pass = run_chain(&one_pass, method, Some(1e-6), 10, 1.0, 1);
        let jacobians = by_linearise.statistics.jacobian_evaluations;
        // Each run took its path: every Jacobian from `linearise`, or every one from the one
        // pass, which also gave the step's first rates (one right-hand side fewer each).
        assert_eq!(differences.calls.get()[1..], [0, 0]);
        assert_eq!(analytic.calls.get()[1..], [jacobians, 0]);
        assert_eq!(one_pass.calls.get()[1..], [0, jacobians]);
        assert_eq!(one_pass.calls.get()[0] + jacobians, analytic.calls.get()[0]);
        // One pass or two, the same rates and Jacobian: the same run to the bit.
        assert_eq!(by_one_pass, by_linearise, "{method:?}");
        // Finite differences: the same steps, 7 right-hand sides more a Jacobian (6 columns
        // and the time derivative), and a solution within a tenth of the tolerance.
        let (fd, an) = (by_differences.statistics, by_linearise.statistics);
        assert_eq!((fd.accepted_steps, fd.rejected_steps), (an.accepted_steps, an.rejected_steps), "{method:?}");
        assert_eq!(fd.rhs_evaluations, an.rhs_evaluations + 7 * jacobians, "{method:?}");
        let apart = chain_difference(&by_differences, &by_linearise);
        assert!(apart < 1e-7, "{method:?}: analytic and finite-difference runs {apart:e} apart");
        for state in [&by_differences, &by_linearise] {
            let (core, quadrature) = chain_error(state, 2e3);
            assert!(core < 2e-5 && quadrature < 2e-5, "{method:?}: error {core:e}, {quadrature:e}");
        }
    }
}

#[test]
fn the_sparse_pattern_and_the_kinematic_pairs_change_the_algebra_not_the_solution() {
    // 200 equal steps of the stiff chain with the analytic Jacobian, its linear systems
    // solved four ways: over the declared 13-entry pattern or dense, with the three
    // positions eliminated or not. Equal steps, so that no accept/reject decision can
    // differ: what is left is round-off (measured at most 1.4e-14 scaled; the dense solve
    // with pairs equals the sparse one to the bit).
    for method in METHODS {
        let sparse_pairs = run_chain(&Chain::<true, false, true, true>::new(2e3), method, None, 200, 1.0, 1);
        let dense_pairs = run_chain(&Chain::<true, false, false, true>::new(2e3), method, None, 200, 1.0, 1);
        let sparse = run_chain(&Chain::<true, false, true, false>::new(2e3), method, None, 200, 1.0, 1);
        let dense = run_chain(&Chain::<true, false, false, false>::new(2e3), method, None, 200, 1.0, 1);
        for (what, other) in
            [("dense, pairs", &dense_pairs), ("sparse, no pairs", &sparse), ("dense, no pairs", &dense)]
        {
            let apart = chain_difference(&sparse_pairs, other);
            assert!(apart < 1e-13, "{method:?}, {what}: {apart:e} from sparse with pairs");
            assert_eq!(other.statistics, sparse_pairs.statistics, "{method:?}, {what}");
        }
        // And the steps were real: the solution is the exact one to the methods' accuracy at
        // h = 5e-3 (measured 1.7e-4 with ROS2S, 5.7e-6 with ROS34PW2).
        let (core, _) = chain_error(&sparse_pairs, 2e3);
        assert!(core < if method == Method::Ros2s { 5e-4 } else { 2e-5 }, "{method:?}: {core:e}");
    }
}
