//! The starved inlet (`oil.starved_inlet = 1`, `ringpack::model::liner`): each ring's
//! inlet is the oil film the rings before it left on the liner. On the README reference it
//! runs the rings on thinner films with more friction than the flooded inlets, and the film a
//! ring meets is the one the ring ahead of it laid: the flooded flow `phi_f h` of the oil
//! ring's rails, met by the second ring on the down-stroke.

use ringpack::cosim::{Inputs, Parameters, Simulation};
use ringpack::model::pack::FILM_GAP;
use ringpack::reference::PressureTrace;

const OMEGA: f64 = 3600.0 * std::f64::consts::PI / 30.0;

/// Runs `cycles` cycles of the README reference at 1-degree steps, handing each step's
/// end to `watch`.
fn run(starved: bool, cycles: usize, mut watch: impl FnMut(usize, &Simulation)) -> Simulation {
    let trace = PressureTrace::reference().unwrap();
    let mut parameters = Parameters::default();
    parameters.oil.starved_inlet = if starved { 1.0 } else { 0.0 };
    let mut simulation = Simulation::new(parameters, Inputs { crank_speed: OMEGA, ..Inputs::default() }, 0.0).unwrap();
    let step = 1f64.to_radians() / OMEGA;
    for k in 0..720 * cycles {
        trace.set_ramp(&mut simulation, 1f64.to_radians(), step).unwrap();
        simulation.do_step(simulation.time(), step).unwrap();
        watch(k + 1, &simulation);
    }
    simulation
}

#[test]
fn a_starved_pack_runs_thinner_films_with_more_friction_than_a_flooded_one() {
    // Measured in cycle 6, both with the asperity barrier: mean films 0.51 / 0.33 / 0.59 um
    // starved against 3.83 / 3.22 / 0.60 um flooded, FMEP 0.361 against 0.243 bar (1.49
    // times): the starved top and second rings run on a fraction of the flooded films, and
    // the pack's friction rises by more than a third.
    let mean_films = |starved: bool| {
        let mut sums = [0.0; 3];
        let simulation = run(starved, 6, |k, simulation| {
            if k > 720 * 5 {
                for (sum, &index) in sums.iter_mut().zip(&FILM_GAP) {
                    *sum += simulation.state.integrator.core[index] / 720.0;
                }
            }
        });
        (sums, simulation.outputs().friction_mean_effective_pressure)
    };
    let (flooded, flooded_fmep) = mean_films(false);
    let (starved, starved_fmep) = mean_films(true);
    println!("mean films flooded {flooded:?}, starved {starved:?}; FMEP {flooded_fmep} and {starved_fmep} Pa");
    assert!(starved[0] < 0.3 * flooded[0] && starved[1] < 0.3 * flooded[1], "{starved:?} against {flooded:?}");
    // The oil ring's flat rails have no wedge to starve: their film stays within 10 %.
    assert!((starved[2] / flooded[2] - 1.0).abs() < 0.1, "{starved:?} against {flooded:?}");
    assert!(starved_fmep > 1.35 * flooded_fmep, "{starved_fmep} against {flooded_fmep}");
}

#[test]
fn on_the_down_stroke_the_second_ring_meets_the_film_the_oil_ring_laid() {
    // Falling, the oil ring meets the supply below (10 um, more than its rails pass) and
    // leaves its flooded flow over the liner, phi_f h_3 (`FaceTable::flooded_fill`); the
    // second ring, a land and a half behind, meets that film. The oil ring's film hardly
    // changes in the few degrees between, so the second ring's inlet film is the oil ring's
    // flooded flow now, within 3 %, at every down-stroke point away from the dead centres.
    let mut checked = 0;
    run(true, 3, |k, simulation| {
        let theta = (k % 360) as f64;
        if k < 720 || !(30.0..150.0).contains(&theta) {
            return;
        }
        let outputs = simulation.outputs();
        if outputs.piston_velocity >= 0.0 {
            return;
        }
        let oil_ring = simulation.state.integrator.core[FILM_GAP[2]];
        let laid = simulation.constants.rings[2].face.flooded_fill(oil_ring, true) * oil_ring;
        let met = outputs.rings[1].inlet_film;
        assert!((met / laid - 1.0).abs() < 0.03, "step {k}: ring 2 meets {met:e} m, ring 3 lays {laid:e} m");
        checked += 1;
    });
    assert!(checked > 100, "{checked} points checked");
}
