//! The analytic linearisation of the pack: the Jacobian from the partial derivatives of
//! each flow and force law, in the same pass as the evaluation its values come from.

use super::evaluate::{mid_flank_gaps, twisted_flank_gaps, PackEvaluation, TWIST_SMOOTHING};
use super::state::*;
use super::PackSystem;
use crate::model::contact::squeeze_force_derivatives;
use crate::model::gas::flank_flow_with_derivatives;
use crate::model::parameters::RING_COUNT;
use crate::ode::Linearisation;

/// A variable of the linearisation: its state column with `d variable / d state` (or
/// `None` for an input, with its rate), and which partial derivative it takes.
type ChainedVariable = (Option<(usize, f64)>, f64, usize);

impl PackSystem<'_> {
    /// Analytic linearisation: the Jacobian from the partial derivatives of each flow and
    /// force law (checked against finite differences in the tests), and the explicit time
    /// derivative from the input ramps and the piston's jerk. Each ring couples only to the
    /// volume above, its groove and the volume below.
    pub fn linearisation(&self, time: f64, core: &CoreState) -> Linearisation<CORE_STATES, QUADRATURES> {
        self.evaluate_with_linearisation(time, core).1
    }

    /// [`Self::evaluate`] and [`Self::linearisation`] in one pass: the flows, forces, film
    /// and twist the partial derivatives need are the values the evaluation is made of, so
    /// a step that takes a fresh Jacobian gets its first right-hand side for nothing.
    pub fn evaluate_with_linearisation(
        &self,
        time: f64,
        core: &CoreState,
    ) -> (PackEvaluation, Linearisation<CORE_STATES, QUADRATURES>) {
        let mut linearisation = Linearisation::zeros();
        let evaluation = self.evaluate_with_linearisation_into(time, core, &mut linearisation);
        (evaluation, linearisation)
    }

    /// [`Self::evaluate_with_linearisation`] with the linearisation written into `result`
    /// (whatever it held is replaced).
    pub fn evaluate_with_linearisation_into(
        &self,
        time: f64,
        core: &CoreState,
        result: &mut Linearisation<CORE_STATES, QUADRATURES>,
    ) -> PackEvaluation {
        let constants = self.constants;
        let inputs = &self.inputs;
        // Pressure of a gas-mass state and d p / d m (GAS_MASSES is the identity map 0..5),
        // each computed once: a land is below one ring and above the next.
        let per_mass: [f64; 5] = std::array::from_fn(|k| constants.pressure_per_mass_now(k, core));
        let pressures: [f64; 5] = std::array::from_fn(|k| core[k].max(0.0) * per_mass[k]);
        let pressure = |state: usize| (pressures[state], if core[state] > 0.0 { per_mass[state] } else { 0.0 });
        *result = Linearisation::zeros();
        let jacobian = &mut result.core_by_core;
        let quadrature = &mut result.quadrature_by_core;
        let (mut evaluation, crank) = self.evaluation_at(time, pressures);
        let (cylinder_pressure, crankcase_pressure) = (evaluation.cylinder_pressure, evaluation.crankcase_pressure);
        let jerk = constants.crank.jerk_from_sin_cos(crank.sin, crank.cos, crank.omega, inputs.omega_rate);
        let (velocity, acceleration) = (evaluation.piston_velocity, evaluation.piston_acceleration);
        let viscosity = inputs.oil_viscosity;
        let enthalpy_per_mass = constants.enthalpy_per_mass;
        let mut total_friction = 0.0;
        for i in 0..RING_COUNT {
            let ring = &constants.rings[i];
            // Each of (p_above, p_groove, p_below): value, and its state column with
            // d p / d m, or for a boundary its input rate d p / dt.
            let (above, above_column, above_rate) = match REGION_ABOVE[i] {
                Some(state) => {
                    let (p, slope) = pressure(state);
                    (p, Some((state, slope)), 0.0)
                }
                None => (cylinder_pressure, None, inputs.cylinder_pressure_rate),
            };
            let (groove, groove_slope) = pressure(GROOVE[i]);
            // The film takes groove volume: d p_g / d h = p_g A_back / V.
            let groove_by_film = groove * ring.back_area * per_mass[GROOVE[i]] / constants.gas_constant_temperature;
            let (below, below_column, below_rate) = match REGION_BELOW[i] {
                Some(state) => {
                    let (p, slope) = pressure(state);
                    (p, Some((state, slope)), 0.0)
                }
                None => (crankcase_pressure, None, inputs.crankcase_pressure_rate),
            };
            let lift = core[RING_LIFT[i]];
            let lift_rate = core[RING_LIFT_RATE[i]];
            // Film and friction: dual numbers through the tabulated film, by the gap, the
            // sliding speed and the groove pressure (which sets the applied load); the edge
            // pressures enter the balance through the gas load's weights.
            let film = constants.ring_film_partials(
                i,
                core[FILM_GAP[i]],
                velocity,
                (above, groove, below),
                (viscosity, inputs.oil_pressure_coefficient),
            );
            total_friction += film.friction;
            let [rate_by_gap, rate_by_speed, rate_by_above, rate_by_groove, rate_by_below] = film.rate_by;
            let [friction_by_gap, friction_by_speed, friction_by_above, friction_by_groove, friction_by_below] =
                film.friction_by;
            // Partials by (p_above, p_groove, p_below, lift, film, piston velocity).
            let film_partials = [rate_by_above, rate_by_groove, rate_by_below, 0.0, rate_by_gap, rate_by_speed];
            let friction_partials =
                [friction_by_above, friction_by_groove, friction_by_below, 0.0, friction_by_gap, friction_by_speed];
            // Twist: the moment balance's implicit derivative by the lift,
            // d psi / d z = -(d R / d z) / R'.
            let twist = self.solve_twist(i, lift, (above, below), film.friction);
            let balance = twist.balance_slope;
            let section = ring.gas_moment_factor;
            let twist_by_friction = -ring.friction_moment_arm / balance;
            let twist_by_lift = -(twist.upper.moment_by_gap + twist.lower.moment_by_gap) / balance;
            let twist_partials = [
                section / balance + twist_by_friction * friction_partials[0],
                twist_by_friction * friction_partials[1],
                -section / balance + twist_by_friction * friction_partials[2],
                twist_by_lift,
                twist_by_friction * friction_partials[4],
                twist_by_friction * friction_partials[5],
            ];
            let (lower_gap, upper_gap) = twisted_flank_gaps(lift, twist.twist, ring);
            let leak = constants.flank_leak_gap;
            let circumference = constants.circumference;
            let orifice = &constants.orifice;
            let upper = flank_flow_with_derivatives(
                above,
                groove,
                upper_gap,
                leak,
                circumference,
                ring.laminar_coefficient,
                orifice,
            );
            let lower = flank_flow_with_derivatives(
                groove,
                below,
                lower_gap,
                leak,
                circumference,
                ring.laminar_coefficient,
                orifice,
            );
            let gap = orifice.mass_flow_with_derivatives(above, below, ring.end_gap_area);
            // Partials with respect to (p_above, p_groove, p_below, lift, film); the upper
            // gap closes as the lift grows.
            // The sealing-edge gaps move with the lift directly and through the twist:
            // d gap_lower / dz = 1 - e' dpsi/dz, d gap_upper / dz = -1 - e' dpsi/dz.
            let smooth = (twist.twist * twist.twist + TWIST_SMOOTHING * TWIST_SMOOTHING).sqrt();
            let edge_by_twist = 0.5 * ring.radial_width * twist.twist / smooth;
            // d gap / d variable of the lower and upper sealing edges.
            let lower_gap_by: [f64; 6] =
                std::array::from_fn(|v| f64::from(u8::from(v == 3)) - edge_by_twist * twist_partials[v]);
            let upper_gap_by: [f64; 6] =
                std::array::from_fn(|v| -f64::from(u8::from(v == 3)) - edge_by_twist * twist_partials[v]);
            let upper_partials: [f64; 6] =
                std::array::from_fn(|v| [upper[1], upper[2], 0.0, 0.0, 0.0, 0.0][v] + upper[3] * upper_gap_by[v]);
            let lower_partials: [f64; 6] =
                std::array::from_fn(|v| [0.0, lower[1], lower[2], 0.0, 0.0, 0.0][v] + lower[3] * lower_gap_by[v]);
            let gap_partials = [gap[1], 0.0, gap[2], 0.0, 0.0, 0.0];
            let area = ring.flank_area;
            // Contact over the tilted flanks (lower gap z - psi r, upper c - z + psi r), the
            // twist following the lift.
            let contact_by_twist = circumference * (-twist.lower.force_by_slope - twist.upper.force_by_slope);
            let contact_by_lift = circumference * (twist.lower.force_by_gap + twist.upper.force_by_gap);
            let (lower_mid, upper_mid) = mid_flank_gaps(lift, ring);
            let (lower_by_gap, lower_by_rate) = squeeze_force_derivatives(
                lower_mid,
                lift_rate,
                viscosity,
                ring.squeeze_coefficient,
                ring.flank_oil_layer,
            );
            let (upper_by_gap, upper_by_rate) = squeeze_force_derivatives(
                upper_mid,
                -lift_rate,
                viscosity,
                ring.squeeze_coefficient,
                ring.flank_oil_layer,
            );
            // Gas, contact (directly by the lift, and through the twist) and flank squeeze
            // (through both sealing-edge gaps).
            let mechanical_partials: [f64; 6] = std::array::from_fn(|v| {
                [-0.5 * area, 0.0, 0.5 * area, contact_by_lift, 0.0, 0.0][v]
                    + contact_by_twist * twist_partials[v]
                    + if v == 3 { lower_by_gap + upper_by_gap } else { 0.0 }
            });
            evaluation.rings[i] = self.ring_evaluation(
                i,
                core,
                (above, below),
                acceleration,
                [upper[0], lower[0], gap[0]],
                (film.values, film.friction),
                &twist,
            );
            let rate_row = RING_LIFT_RATE[i];
            let film_row = FILM_GAP[i];
            jacobian[(RING_LIFT[i], rate_row)] = 1.0;
            jacobian[(rate_row, rate_row)] = (lower_by_rate + upper_by_rate) / ring.mass;
            result.core_by_time[rate_row] -= jerk;
            // Each variable: its column with its chain factor (or the time derivative with
            // the input's rate), and which partial it takes. The groove pressure enters twice:
            // through the groove's mass and through the film's share of its volume.
            let variables: [ChainedVariable; 7] = [
                (above_column, above_rate, 0),
                (Some((GROOVE[i], groove_slope)), 0.0, 1),
                (Some((film_row, groove_by_film)), 0.0, 1),
                (below_column, below_rate, 2),
                (Some((RING_LIFT[i], 1.0)), 0.0, 3),
                (Some((film_row, 1.0)), 0.0, 4),
                (None, acceleration, 5),
            ];
            for &(column, time_rate, v) in variables.iter() {
                let factor = column.map_or(time_rate, |(_, slope)| slope);
                if factor == 0.0 {
                    continue;
                }
                let d_upper = upper_partials[v] * factor;
                let d_lower = lower_partials[v] * factor;
                let d_gap = gap_partials[v] * factor;
                let d_friction = friction_partials[v] * factor;
                // Write straight into the column (or the time derivative): at most five
                // core rows and four quadrature rows are touched.
                let (core_target, quadrature_target): (&mut [f64], &mut [f64]) = match column {
                    Some((column, _)) => (
                        &mut jacobian.as_mut_slice()[column * CORE_STATES..(column + 1) * CORE_STATES],
                        &mut quadrature.as_mut_slice()[column * QUADRATURES..(column + 1) * QUADRATURES],
                    ),
                    None => (result.core_by_time.as_mut_slice(), result.quadrature_by_time.as_mut_slice()),
                };
                if let Some(row) = REGION_ABOVE[i] {
                    core_target[row] -= d_upper + d_gap;
                }
                core_target[GROOVE[i]] += d_upper - d_lower;
                if let Some(row) = REGION_BELOW[i] {
                    core_target[row] += d_lower + d_gap;
                }
                core_target[rate_row] += (mechanical_partials[v] * factor + d_friction) / ring.mass;
                core_target[film_row] += film_partials[v] * factor;
                quadrature_target[FRICTION_WORK] -= velocity * d_friction;
                if i == 0 {
                    quadrature_target[CYLINDER_OUTFLOW] += d_upper + d_gap;
                    if gap[0] < 0.0 {
                        quadrature_target[BLOWBACK_MASS] -= d_gap;
                    }
                    if lower[0] < 0.0 {
                        quadrature_target[BLOWBACK_MASS] -= d_lower;
                    }
                    if upper[0] < 0.0 {
                        quadrature_target[CREVICE_RETURN_MASS] -= d_upper;
                    }
                }
                if i + 1 == RING_COUNT {
                    quadrature_target[BLOWBY_MASS] += d_lower + d_gap;
                }
                quadrature_target[RING_GAP_MASS[i]] += d_gap;
                quadrature_target[RING_LOWER_FLANK_MASS[i]] += d_lower;
                quadrature_target[RING_UPPER_FLANK_MASS[i]] += d_upper;
                if i == 0 {
                    quadrature_target[CYLINDER_ENTHALPY_OUTFLOW] += enthalpy_per_mass * (d_upper + d_gap);
                }
            }
        }
        // Friction power -F v: the velocity's own rate.
        result.quadrature_by_time[FRICTION_WORK] -= total_friction * acceleration;
        evaluation
    }
}
