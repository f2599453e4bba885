//! Quasi-static film thickness and friction of the top ring against sliding speed at
//! mid-compression loads (lubrication building blocks of issue 3; not yet in the FMU).
//! Also the cost of one Reynolds solve, by the active set and in one pass.
//! Run: `cargo run --release --example film_check`.

use ringpack::model::contact::{equivalent_modulus, AsperityContact};
use ringpack::model::lubrication::*;

fn main() {
    let contact = AsperityContact::new(0.5e-6, 0.04, 0.001, equivalent_modulus(110e9, 0.3, 110e9, 0.3), 10.0);
    let viscosity =
        ringpack::model::oil::roelands_viscosity(&ringpack::model::ModelParameters::default().oil, 430.0, 0.0);
    let applied = elastic_load(10.0, 0.078) + 5e5 * 2e-3;
    println!("top ring, 10 N tangential force, 5 bar behind, 5 -> 2 bar across, eta {:.2} mPa s", viscosity * 1e3);
    println!("speed m/s   h_min um   viscous N   boundary N   active-set solves");
    for speed in [0.1, 0.3, 1.0, 3.0, 6.0, 12.0] {
        let template = FilmConditions {
            width: 2e-3,
            minimum_gap: 1e-6,
            profile: FaceProfile::Barrel { crown_height: 5e-6 },
            sliding_velocity: speed,
            squeeze_rate: 0.0,
            viscosity,
            pressure_upper: 5e5,
            pressure_lower: 2e5,
            cavitation_pressure: 0.3e5,
            roughness: 0.5e-6,
        };
        let gap = equilibrium_gap::<41>(&template, &contact, applied);
        let at = FilmConditions { minimum_gap: gap, ..template };
        let film = solve_film::<41>(&at);
        let boundary = boundary_friction::<41>(&at, &contact, 0.04, 2e6, 0.17);
        let circumference = std::f64::consts::PI * 0.078;
        println!(
            "{speed:8.1}   {:8.3}   {:9.2}   {:10.2}   {}",
            gap * 1e6,
            film.viscous_friction * circumference,
            boundary * circumference,
            film.iterations
        );
    }
    let started = std::time::Instant::now();
    let template = FilmConditions {
        width: 2e-3,
        minimum_gap: 2e-6,
        profile: FaceProfile::Barrel { crown_height: 5e-6 },
        sliding_velocity: 12.0,
        squeeze_rate: -1e-4,
        viscosity,
        pressure_upper: 5e5,
        pressure_lower: 2e5,
        cavitation_pressure: 0.3e5,
        roughness: 0.5e-6,
    };
    let mut sum = 0.0;
    for k in 0..100_000 {
        let conditions = FilmConditions { minimum_gap: 2e-6 + k as f64 * 1e-12, ..template };
        sum += solve_film::<41>(&conditions).load;
    }
    println!(
        "one 41-node Reynolds solve with cavitation (active set): {:.2} us (checksum {sum:.3e})",
        started.elapsed().as_secs_f64() * 10.0
    );
    let started = std::time::Instant::now();
    let mut sum = 0.0;
    for k in 0..100_000 {
        let conditions = FilmConditions { minimum_gap: 2e-6 + k as f64 * 1e-12, ..template };
        sum += film_load_direct::<81>(&conditions).unwrap_or(f64::NAN);
    }
    println!(
        "one 81-node one-pass load (film_load_direct): {:.2} us (checksum {sum:.3e})",
        started.elapsed().as_secs_f64() * 10.0
    );
}
