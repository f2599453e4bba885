//! The linearisation of the pack: the evaluation of [`super::evaluate`] run in dual numbers
//! over each ring's [`lane`]s, its terms' derivatives written into the Jacobian's columns.
//! The values are the right-hand side's, bit for bit, so a step that takes a fresh Jacobian
//! gets its first right-hand side for nothing.

use super::evaluate::{lane, PackEvaluation, RateSink, Rates};
use super::state::*;
use super::{Boundary, PackSystem};
use crate::model::dual::Dual;
use crate::model::parameters::RING_COUNT;
use crate::ode::Linearisation;

/// A ring's evaluation variable: its value and its derivatives by the ring's lanes.
pub type RingDual = Dual<{ lane::COUNT }>;

/// The state column of each of ring `i`'s lanes but time (`None` for an input: the
/// cylinder above ring 1, the crankcase below the oil ring). A constant, so that the
/// scatter below unrolls into fixed entries.
const LANE_COLUMNS: [[Option<usize>; lane::TIME]; RING_COUNT] = {
    let mut columns = [[None; lane::TIME]; RING_COUNT];
    let mut i = 0;
    while i < RING_COUNT {
        columns[i][lane::ABOVE] = REGION_ABOVE[i];
        columns[i][lane::GROOVE] = Some(GROOVE[i]);
        columns[i][lane::BELOW] = REGION_BELOW[i];
        columns[i][lane::LIFT] = Some(RING_LIFT[i]);
        columns[i][lane::LIFT_RATE] = Some(RING_LIFT_RATE[i]);
        columns[i][lane::FILM] = Some(FILM_GAP[i]);
        i += 1;
    }
    columns
};

/// The rates and the Jacobian: each term's value into the rates, the derivatives of a row's
/// terms, summed, into the ring's columns and the time derivative.
struct JacobianSink<'a> {
    rates: Rates,
    result: &'a mut Linearisation<CORE_STATES, QUADRATURES>,
}

/// `sum sign * gradient` of a row's terms.
#[inline(always)]
fn row_gradient<const K: usize>(terms: &[(f64, &RingDual); K]) -> [f64; lane::COUNT] {
    let mut gradient = [0.0; lane::COUNT];
    for (sign, term) in terms {
        for (g, t) in gradient.iter_mut().zip(term.gradient) {
            *g += sign * t;
        }
    }
    gradient
}

impl RateSink<RingDual> for JacobianSink<'_> {
    #[inline(always)]
    fn core<const K: usize>(&mut self, ring: usize, row: usize, terms: [(f64, &RingDual); K]) {
        for (sign, term) in terms {
            self.rates.core[row] += sign * term.value;
        }
        let gradient = row_gradient(&terms);
        for (lane, column) in LANE_COLUMNS[ring].iter().enumerate() {
            if let Some(column) = *column {
                // A state the solver will reject (NaN or infinite somewhere) may spread
                // non-finite derivatives anywhere; a finite one outside the pattern is a bug.
                debug_assert!(
                    gradient[lane] == 0.0 || !gradient[lane].is_finite() || JACOBIAN_PATTERN[row][column],
                    "d rate {row} / d state {column} is outside the Jacobian's pattern"
                );
                self.result.core_by_core[(row, column)] += gradient[lane];
            }
        }
        self.result.core_by_time[row] += gradient[lane::TIME];
    }
    #[inline(always)]
    fn quadrature<const K: usize>(&mut self, ring: usize, row: usize, terms: [(f64, &RingDual); K]) {
        for (sign, term) in terms {
            self.rates.quadrature[row] += sign * term.value;
        }
        let gradient = row_gradient(&terms);
        for (lane, column) in LANE_COLUMNS[ring].iter().enumerate() {
            if let Some(column) = *column {
                self.result.quadrature_by_core[(row, column)] += gradient[lane];
            }
        }
        self.result.quadrature_by_time[row] += gradient[lane::TIME];
    }
    fn values(&self) -> &Rates {
        &self.rates
    }
}

impl<B: Boundary> PackSystem<'_, B> {
    /// The linearisation: the Jacobian by the state and the explicit time derivative (the
    /// input ramps and the piston's jerk), exact derivatives of the right-hand side's own
    /// code (checked against finite differences in the tests). Each ring couples only to
    /// the volume above, its groove and the volume below.
    pub fn linearisation(&self, time: f64, core: &CoreState) -> Linearisation<CORE_STATES, QUADRATURES> {
        self.evaluate_with_linearisation(time, core).1
    }

    /// [`Self::evaluate`] and [`Self::linearisation`] in one pass.
    pub fn evaluate_with_linearisation(
        &self,
        time: f64,
        core: &CoreState,
    ) -> (PackEvaluation, Linearisation<CORE_STATES, QUADRATURES>) {
        let mut linearisation = Linearisation::zeros();
        let (evaluation, _) = self.evaluate_with_linearisation_into(time, core, &mut linearisation);
        (evaluation, linearisation)
    }

    /// [`Self::evaluate_with_linearisation`] with the linearisation written into `result`
    /// (whatever it held is replaced), and the rates.
    pub fn evaluate_with_linearisation_into(
        &self,
        time: f64,
        core: &CoreState,
        result: &mut Linearisation<CORE_STATES, QUADRATURES>,
    ) -> (PackEvaluation, Rates) {
        *result = Linearisation::zeros();
        let mut sink = JacobianSink { rates: Rates::zeros(), result };
        let evaluation = self.evaluate_into::<RingDual>(time, core, &mut sink);
        (evaluation, sink.rates)
    }
}
