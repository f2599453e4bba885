//! The running-face film as a ring's balance sees it: the face tables' inputs from the
//! pressures and the oil, the film's rate and the axial friction on the ring (viscous shear
//! and boundary friction), over [`Scalar`] (plain numbers, or with their partial
//! derivatives).

use std::array::from_fn;

use super::constants::PackConstants;
use super::evaluate::RingVariables;
use crate::model::dual::{Dual, Scalar};
use crate::model::film::{FaceInputs, FaceResponse, FaceTable, FilmValues};
use crate::model::parameters::RING_COUNT;

/// Sliding speed (m/s) over which boundary friction turns round at a dead centre: the
/// piston takes about 10 us (0.2 deg at 3600 rpm) to cross it.
pub const FRICTION_SMOOTHING_SPEED: f64 = 0.05;
/// Ambient pressure (Pa) that the film viscosity's gauge pressure is taken from.
const AMBIENT_PRESSURE: f64 = crate::model::parameters::ATMOSPHERIC_PRESSURE;

/// A ring's running-face film in its balance: the table's response in plain numbers (for
/// the outputs), and the film's rate (m/s) and the axial friction on the ring (N, up
/// positive) of type `S`.
#[derive(Clone, Copy, Debug)]
pub struct RingFilm<S> {
    pub response: FaceResponse,
    pub rate: S,
    pub friction: S,
    /// The applied load (elastic plus groove back pressure) less the gas load on the face
    /// (N/m): what the film and the asperities carry. Negative when the gas on the face
    /// outweighs what presses the ring on the liner: the ring collapses radially
    /// ([`crate::model::film`]). Its derivative leaves out the gas weight's slope in `h`.
    pub collapse_margin: S,
    /// The inlet's oil film (m; infinite while flooded) and the starvation factor on the
    /// sliding speed ([`FaceTable::starvation`]; 1 flooded).
    pub inlet_film: f64,
    pub starvation: f64,
}

/// What a face table is evaluated at, of type `S`: its gap, the sliding speed, the applied
/// load (elastic plus groove back pressure, N/m), the Roelands viscosity at the face's mean
/// pressure and the gas pressures at the face's upper and lower edges.
#[derive(Clone, Copy, Debug)]
struct FilmArguments<S> {
    gap: S,
    sliding_velocity: S,
    applied_load: S,
    viscosity: S,
    pressure_upper: S,
    pressure_lower: S,
}

impl<S: Scalar> FilmArguments<S> {
    fn values(&self) -> FaceInputs {
        FaceInputs {
            gap: self.gap.value(),
            sliding_velocity: self.sliding_velocity.value(),
            viscosity: self.viscosity.value(),
            pressure_upper: self.pressure_upper.value(),
            pressure_lower: self.pressure_lower.value(),
            applied_load: self.applied_load.value(),
        }
    }

    /// A ring film computed in the film's own variables ([`FilmDual`]) carried into `S` by
    /// the chain rule. The gas load `b (w (p_U - p_B) + p_B)` that the table subtracts from
    /// the applied load (`b` the face width, `w` the table's weight at this gap) makes the
    /// edge pressures act through its load variable as well.
    fn lift(&self, film: &RingFilm<FilmDual>, gas_weight: f64, width: f64) -> RingFilm<S> {
        let difference = self.pressure_upper - self.pressure_lower;
        let load = self.collapse_margin(gas_weight, width);
        let arguments = [self.gap, self.sliding_velocity, load, self.viscosity, difference];
        let lift = |dual: FilmDual| S::chain(dual.value, arguments, dual.gradient);
        RingFilm {
            response: film.response,
            rate: lift(film.rate),
            friction: lift(film.friction),
            collapse_margin: load,
            inlet_film: film.inlet_film,
            starvation: film.starvation,
        }
    }

    /// The applied load less the gas load `b (w (p_U - p_B) + p_B)` (N/m), `w` the table's
    /// weight at this gap, `b` the face width.
    fn collapse_margin(&self, gas_weight: f64, width: f64) -> S {
        let difference = self.pressure_upper - self.pressure_lower;
        self.applied_load - (difference * gas_weight + self.pressure_lower) * width
    }
}

/// The table's response with its partial derivatives by its own four variables (gap,
/// sliding velocity, applied load, viscosity: [`FaceTable::respond_with_derivatives`]),
/// and by a fifth, the edge pressures' difference `p_U - p_B`, which the table takes as
/// given: it acts through the gas-driven shear, `(p_U - p_B)` times the table's
/// coefficient (the pressures' other effect, through the gas load, is below in
/// [`FilmArguments::lift`]).
fn respond_with_derivatives(face: &FaceTable, inputs: &FaceInputs) -> FilmValues<FilmDual> {
    let film = face.respond_with_derivatives(inputs);
    let widen = |dual: Dual, by_difference: f64| {
        let [a, b, c, d] = dual.gradient;
        FilmDual { value: dual.value, gradient: [a, b, c, d, by_difference] }
    };
    FilmValues {
        gap_rate: widen(film.gap_rate, 0.0),
        gas_load: film.gas_load,
        hydrodynamic_load: film.hydrodynamic_load,
        asperity_load: widen(film.asperity_load, 0.0),
        viscous_friction: widen(film.viscous_friction, film.gas_shear_coefficient),
        contact_area: widen(film.contact_area, 0.0),
        gas_weight: film.gas_weight,
        gas_shear_coefficient: film.gas_shear_coefficient,
    }
}

/// The film's variables with derivatives: gap, sliding velocity, applied load, viscosity
/// and the edge pressures' difference.
type FilmDual = Dual<5>;

impl PackConstants {
    /// The face film's arguments for ring `i`: its applied load (elastic plus groove-back
    /// pressure) and the Roelands viscosity at the face's mean pressure.
    fn film_arguments<S: Scalar>(
        &self,
        i: usize,
        gap: S,
        piston_velocity: S,
        (above, groove, below): (S, S, S),
        (viscosity_at_zero_pressure, pressure_coefficient): (f64, f64),
        starvation: Option<S>,
    ) -> FilmArguments<S> {
        let ring = &self.rings[i];
        let applied_load = groove * ring.axial_height + ring.elastic_load;
        let mean_gauge = groove + ring.elastic_pressure - AMBIENT_PRESSURE;
        let viscosity = S::exp(mean_gauge.positive_part() * pressure_coefficient) * viscosity_at_zero_pressure;
        // The liner moves past the ring at -v: along +x (downward) when the piston rises. A
        // starved inlet builds the pressure of a flooded one sliding slower.
        let sliding_velocity = match starvation {
            Some(factor) => piston_velocity * factor,
            None => piston_velocity,
        };
        FilmArguments { gap, sliding_velocity, applied_load, viscosity, pressure_upper: above, pressure_lower: below }
    }

    /// Each ring's film: its rate and the axial friction on the ring (N, up positive),
    /// viscous shear plus boundary friction `tau0 A_e + zeta W_a` against the sliding
    /// direction. In plain numbers the rings' films are solved side by side
    /// ([`FaceTable::respond_each`]); with derivatives ring by ring (side by side, the dual
    /// numbers of three faces spill out of the registers: 2 % slower over the benchmark).
    pub fn ring_films<S: Scalar>(
        &self,
        variables: &[RingVariables<S>; RING_COUNT],
        piston_velocity: S,
        oil: (f64, f64),
        inlet_films: Option<[S; RING_COUNT]>,
    ) -> [RingFilm<S>; RING_COUNT] {
        let falling = piston_velocity.value() < 0.0;
        let starvation: Option<[S; RING_COUNT]> =
            inlet_films.map(|films| from_fn(|i| self.rings[i].face.starvation(variables[i].film, films[i], falling)));
        let arguments = |i: usize| {
            let v = &variables[i];
            let factor = starvation.map(|s| s[i]);
            self.film_arguments(i, v.film, piston_velocity, (v.above, v.groove, v.below), oil, factor)
        };
        let inlet = |i: usize| {
            let film = inlet_films.map_or(f64::INFINITY, |films| films[i].value());
            (film, starvation.map_or(1.0, |s| s[i].value()))
        };
        if S::DERIVATIVES {
            // Friction in the film's own five variables ([`FilmDual`]), then carried into
            // `S`: two values lifted instead of the four the friction is made of.
            let direction = friction_direction(FilmDual::variable(piston_velocity.value(), 1));
            from_fn(|i| {
                let face = &self.rings[i].face;
                let arguments = arguments(i);
                let response = respond_with_derivatives(face, &arguments.values());
                let film = self.ring_film(i, &response, direction, inlet(i));
                arguments.lift(&film, response.gas_weight, face.key.width)
            })
        } else {
            let direction = friction_direction(piston_velocity);
            let tables = self.rings.each_ref().map(|ring| &*ring.face);
            let arguments: [FilmArguments<S>; RING_COUNT] = from_fn(arguments);
            let responses = FaceTable::respond_each(tables, arguments.map(|a| a.values()));
            from_fn(|i| {
                let film = self.ring_film(i, &responses[i].constants(), direction, inlet(i));
                let margin = arguments[i].collapse_margin(responses[i].gas_weight, tables[i].key.width);
                RingFilm { collapse_margin: margin, ..film }
            })
        }
    }

    /// Ring `i`'s film rate and axial friction from its face's response.
    #[inline]
    fn ring_film<T: Scalar>(
        &self,
        i: usize,
        film: &FilmValues<T>,
        direction: T,
        (inlet_film, starvation): (f64, f64),
    ) -> RingFilm<T> {
        let boundary =
            film.contact_area * self.rings[i].boundary_shear + film.asperity_load * self.asperity_friction_coefficient;
        RingFilm {
            response: film.values(),
            rate: film.gap_rate,
            friction: (film.viscous_friction + boundary * direction) * (-self.circumference),
            collapse_margin: T::constant(0.0),
            inlet_film,
            starvation,
        }
    }
}

/// Direction of boundary friction: `sign(v)` smoothed over
/// [`FRICTION_SMOOTHING_SPEED`], `v / sqrt(v^2 + v0^2)`.
#[inline]
fn friction_direction<S: Scalar>(piston_velocity: S) -> S {
    let smoothing = FRICTION_SMOOTHING_SPEED * FRICTION_SMOOTHING_SPEED;
    let inverse_speed = S::constant(1.0) / (piston_velocity * piston_velocity + smoothing).sqrt();
    piston_velocity * inverse_speed
}
