//! The piston's secondary motion (issue 14, item 3; `ringpack::model::piston`): a symmetric
//! piston under a symmetric load stays centred, a pin offset tilts it, a skirt without
//! clearance holds it still, over the reference
//! cycle it crosses the clearance at firing TDC (piston slap) within what the skirt's
//! clearance and barrel allow, and it leaves the rings as they were (one-way: they do not
//! feel it yet).

use ringpack::cosim::{Inputs, Parameters, Simulation};

#[path = "support/reference_run.rs"]
mod reference_run;
use reference_run::{blowby_per_cycle, run_reference, OMEGA};

fn with_piston(set: impl FnOnce(&mut Parameters), inputs: Inputs) -> Simulation {
    let mut parameters = Parameters::default();
    parameters.piston.secondary_motion = 1.0;
    set(&mut parameters);
    Simulation::new(parameters, inputs, 0.0).unwrap()
}

#[test]
fn a_centred_pin_under_a_held_crank_at_tdc_keeps_the_piston_centred_and_an_offset_tilts_it() {
    // The crank held at firing TDC (omega 0) under 50 bar: the rod stands on the cylinder's
    // axis, so nothing pushes the piston sideways or turns it.
    let inputs = Inputs { crank_speed: 0.0, cylinder_pressure: 50e5, ..Inputs::default() };
    let step = 1e-4;
    let mut centred = with_piston(|_| {}, inputs);
    for _ in 0..50 {
        centred.do_step(centred.time(), step).unwrap();
    }
    assert!(centred.state.piston.core.iter().all(|&v| v == 0.0), "{:?}", centred.state.piston.core);
    let outputs = centred.outputs();
    assert_eq!((outputs.piston_lateral, outputs.piston_tilt), (0.0, 0.0));
    assert!((outputs.skirt_thinnest_film - 25e-6).abs() < 1e-18);
    // A 1 mm pin offset: the rod leans (its lower end on the axis, its upper at the pin) and
    // the gas force, on the axis, turns the piston about the pin: it moves and tilts.
    let mut offset = with_piston(|p| p.engine.pin_offset = 1e-3, inputs);
    for _ in 0..50 {
        offset.do_step(offset.time(), step).unwrap();
    }
    let outputs = offset.outputs();
    println!(
        "offset pin: x {:e} m, tilt {:e} rad, film {:e} m",
        outputs.piston_lateral, outputs.piston_tilt, outputs.skirt_thinnest_film
    );
    assert!(outputs.piston_lateral.abs() > 1e-6 && outputs.piston_tilt.abs() > 1e-6);
    assert!(outputs.skirt_thinnest_film < 25e-6);
}

#[test]
fn a_centred_pin_in_a_skirt_without_clearance_does_not_move() {
    // The skirt a plain cylinder at the least clearance the range allows (1 um, the
    // roughness) with the pin and the centre of gravity on the axis: over the reference
    // cycles the film and the asperities leave the piston no room (measured: the skirt's
    // ends within 8.8 nm of the axis over these three cycles, 13.5 nm in the sixth, the film
    // at least 0.99 um), where the default skirt sweeps across its 25 um (the next test).
    let mut simulation = with_piston(
        |p| {
            p.piston.clearance = 1e-6;
            p.piston.barrel = 0.0;
        },
        Inputs { crank_speed: OMEGA, ..Inputs::default() },
    );
    let (mut largest, mut thinnest) = (0f64, f64::INFINITY);
    run_reference(&mut simulation, 3, |s| {
        let o = s.outputs();
        largest = largest.max(o.piston_top.abs()).max(o.piston_bottom.abs());
        thinnest = thinnest.min(o.skirt_thinnest_film);
    });
    println!("largest displacement {:.2} nm, thinnest film {:.3} um", largest * 1e9, thinnest * 1e6);
    assert!(largest < 0.02e-6, "{largest}");
    assert!(thinnest > 0.95e-6, "{thinnest}");
}

#[test]
fn over_the_reference_cycle_the_piston_slaps_across_its_clearance_at_firing_tdc() {
    let mut simulation = with_piston(|_| {}, Inputs { crank_speed: OMEGA, ..Inputs::default() });
    let tdc = 2 * 720;
    let (mut lateral, mut tilt, mut film, mut friction) = (Vec::new(), Vec::new(), f64::INFINITY, 0f64);
    let mut ends = Vec::new();
    run_reference(&mut simulation, 3, |s| {
        let o = s.outputs();
        ends.push((o.piston_top, o.piston_bottom));
        lateral.push(o.piston_lateral);
        tilt.push(o.piston_tilt);
        film = film.min(o.skirt_thinnest_film);
        friction = friction.max(o.skirt_friction.abs());
    });
    let third = &lateral[tdc..];
    let (low, high) = third.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let largest_tilt = tilt[tdc..].iter().fold(0f64, |m, t| m.max(t.abs()));
    println!(
        "cycle 3: pin from {:.1} to {:.1} um, largest tilt {:.2e} rad, thinnest skirt film {:.2} um, largest friction {:.1} N",
        low * 1e6,
        high * 1e6,
        largest_tilt,
        film * 1e6,
        friction
    );
    println!("before firing TDC {:.1} um, 20 degrees after {:.1} um", lateral[tdc - 20] * 1e6, lateral[tdc + 20] * 1e6);
    // Compression pushes it to the anti-thrust side, combustion across to the thrust side:
    // the slap, within 20 degrees of firing TDC (measured -3.4 um at -10, +5.1 um at +20).
    assert!(lateral[tdc - 10] < 0.0 && lateral[tdc + 20] > 0.0);
    // The skirt's top sweeps across its clearance (measured -9.8 to +23.1 um), its edges
    // no further out than the clearance and the barrel (40 um) and the asperities allow.
    let (top_low, top_high) =
        ends[tdc..].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), e| (a.min(e.0), b.max(e.0)));
    assert!(top_high - top_low > 25e-6, "{top_low} {top_high}");
    assert!(ends.iter().all(|e| e.0.abs() < 41e-6 && e.1.abs() < 41e-6));
    // The pin moves less (measured -3.9 to +10.8 um): the piston rocks about it.
    assert!(high - low > 10e-6 && high - low < top_high - top_low, "{low} {high}");
    // A tilt the skirt's edges allow: at most 2 x (25 + 15) um over 40 mm, 2e-3 rad
    // (measured 1.35e-3, the pin above the skirt's middle). The paper's authors' own model of
    // a single-cylinder low-displacement diesel (Duarte Forero et al., Lubricants 8, 97,
    // 2020) tilts at up to 4 rad/s; this one at 1.3 rad/s.
    assert!(largest_tilt > 1e-4 && largest_tilt < 2e-3, "{largest_tilt}");
}

#[test]
fn the_rings_do_not_feel_the_pistons_motion_yet() {
    let inputs = Inputs { crank_speed: OMEGA, ..Inputs::default() };
    let off = blowby_per_cycle(&mut Simulation::new(Parameters::default(), inputs, 0.0).unwrap(), 2);
    let on = blowby_per_cycle(&mut with_piston(|_| {}, inputs), 2);
    assert_eq!(off.iter().map(|b| b.to_bits()).collect::<Vec<_>>(), on.iter().map(|b| b.to_bits()).collect::<Vec<_>>());
}

#[test]
fn a_restored_state_repeats_the_pistons_motion_bit_for_bit() {
    let inputs = Inputs { crank_speed: OMEGA, ..Inputs::default() };
    let mut simulation = with_piston(|_| {}, inputs);
    run_reference(&mut simulation, 1, |_| {});
    let (state, jacobian) = (simulation.state, simulation.jacobian());
    let mut first = Vec::new();
    run_reference(&mut simulation, 1, |s| first.push(s.state.piston.core));
    simulation.restore(state, jacobian);
    let mut second = Vec::new();
    run_reference(&mut simulation, 1, |s| second.push(s.state.piston.core));
    assert!(first == second);
}
