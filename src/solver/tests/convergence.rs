//! Convergence: the global error falls with the tolerance, and in equal steps by `2^p` a
//! halving, `p` the method's order, on a forced scalar problem and on the nonlinear chain,
//! where only ROS34PW2 (a W-method) keeps its order with a wrong Jacobian.

use nalgebra::{SVector, Vector1};

use super::chain::{chain_error, run_chain, Analytic};
use super::stiff_problems::Decay;
use super::{with, METHODS};
use crate::math;
use crate::solver::{Method, OdeSystem, Rosenbrock, SolverSettings, SolverState};

#[test]
fn tighter_tolerance_reduces_the_error_with_it() {
    // Error ~ tol: the global error should fall roughly with the tolerance.
    for (method, jacobian_max_age) in METHODS.into_iter().flat_map(|m| [(m, 1), (m, 8)]) {
        let mut errors = Vec::new();
        for tolerance in [1e-4, 1e-6, 1e-8] {
            let mut solver = Rosenbrock::<1, 1>::new(SolverSettings {
                relative_tolerance: tolerance,
                absolute_tolerance_factor: tolerance,
                max_step: 1.0,
                jacobian_max_age,
                ..with(method)
            });
            let mut state = SolverState::new(0.0, Vector1::new(1.0), Vector1::new(0.0));
            solver.advance_to(&Decay, &mut state, 0.1).unwrap();
            errors.push((state.core[0] - math::exp(-5.0f64)).abs());
        }
        assert!(errors[1] < errors[0] / 10.0, "{method:?}: {errors:?}");
        assert!(errors[2] < errors[1] / 10.0, "{method:?}: {errors:?}");
    }
}

/// Fixed-step convergence on a smooth non-autonomous linear problem
/// y' = -2 y + cos t + 2 sin t (exact y = sin t + C e^(-2t)): halving the step must cut the
/// error by about 2^p, p the method's order (3 for ROS34PW2, with a fresh Jacobian and
/// kept as a W-method, 2 for ROS2S).
struct Forced;

impl OdeSystem<1, 0> for Forced {
    fn rhs(&self, t: f64, y: &SVector<f64, 1>) -> (SVector<f64, 1>, SVector<f64, 0>) {
        (Vector1::new(-2.0 * y[0] + math::cos(t) + 2.0 * math::sin(t)), SVector::zeros())
    }
    fn core_scale(&self) -> SVector<f64, 1> {
        Vector1::new(1.0)
    }
    fn quadrature_scale(&self) -> SVector<f64, 0> {
        SVector::zeros()
    }
}

#[test]
fn fixed_step_convergence_has_the_methods_order() {
    for (method, jacobian_max_age) in METHODS.into_iter().flat_map(|m| [(m, 1), (m, 8)]) {
        let mut errors = Vec::new();
        for steps in [20, 40, 80] {
            let mut solver = Rosenbrock::<1, 0>::new(SolverSettings {
                relative_tolerance: 1e3,
                absolute_tolerance_factor: 1e3,
                max_step: 1.0 / steps as f64,
                jacobian_max_age,
                jacobian_reuse_error: if jacobian_max_age > 1 { 1e6 } else { 0.0 },
                ..with(method)
            });
            let mut state = SolverState::new(0.0, Vector1::new(1.0), SVector::zeros());
            for k in 1..=steps {
                solver.advance_to(&Forced, &mut state, k as f64 / steps as f64).unwrap();
            }
            let exact = math::sin(1f64) + math::exp(-2.0f64);
            errors.push((state.core[0] - exact).abs());
        }
        let order = math::log2(errors[1] / errors[2]);
        let expected = if method == Method::Ros2s { 1.8..2.3 } else { 2.7..3.5 };
        assert!(
            expected.contains(&order),
            "{method:?}, age {jacobian_max_age}: observed order {order}, errors {errors:?}"
        );
    }
}

#[test]
fn order_on_the_chain_is_the_methods_and_only_ros34pw2_keeps_it_with_a_wrong_jacobian() {
    // The non-stiff chain (nonlinear springs, damping 0.4 on the last mass) in 50, 100 and
    // 200 equal steps over 1 s; observed order log2(e(h) / e(h/2)) of the states and of the
    // quadrature (the dissipated energy, riding in the same stages). Measured, last halving:
    // exact Jacobian ROS2S 1.99 / 2.05, ROS34PW2 2.99 / 2.98; a Jacobian whose velocity rows
    // are 0.7 of the true ones: ROS34PW2 2.99 / 2.91 (a W-method), ROS2S 1.02 / 0.99 (it is
    // not: `sum b g` = 0.207, see the tableau test); a Jacobian kept for 8 steps: ROS2S
    // 2.07 / 1.95 (the kept Jacobian is off by O(8 h), which costs it an order of its local
    // error, not of its global one), ROS34PW2 2.98 / 2.92.
    let observed = |method: Method, factor: f64, age: u32| {
        let errors: Vec<(f64, f64)> = [50, 100, 200]
            .into_iter()
            .map(|steps| {
                let mut chain = Analytic::new(0.4);
                chain.jacobian_factor = factor;
                chain_error(&run_chain(&chain, method, None, steps, 1.0, age), 0.4)
            })
            .collect();
        (math::log2(errors[1].0 / errors[2].0), math::log2(errors[1].1 / errors[2].1), errors)
    };
    for (method, factor, age, order) in [
        (Method::Ros2s, 1.0, 1, 2.0),
        (Method::Ros34pw2, 1.0, 1, 3.0),
        (Method::Ros34pw2, 0.7, 1, 3.0),
        (Method::Ros2s, 0.7, 1, 1.0),
        (Method::Ros2s, 1.0, 8, 2.0),
        (Method::Ros34pw2, 1.0, 8, 3.0),
    ] {
        let (core, quadrature, errors) = observed(method, factor, age);
        let what =
            format!("{method:?}, Jacobian x {factor}, age {age}: orders {core:.3} / {quadrature:.3}, {errors:?}");
        assert!((core - order).abs() < 0.15, "{what}");
        assert!((quadrature - order).abs() < 0.2, "{what}");
    }
}
