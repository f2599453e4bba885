//! The parameters, declared after the outputs, with the value references of the two
//! retired oil-density parameters and of the two inputs that were parameters once.

use super::units::*;
use super::TableBuilder;
use crate::cosim::simulation::{Input, FOUR_PI};
use crate::model::conformity::DISTORTION_ORDERS;
use crate::model::parameters::RING_COUNT;

/// Why the oil density's two parameters went.
const DENSITY_RETIRED: &str = "the oil density entered nothing (the Reynolds equation, paper Eq. 18, is \
                               incompressible), so its parameters were removed";

pub(super) fn declare(t: &mut TableBuilder) {
    use Input::*;
    use Unit::*;
    // Parameters.
    t.parameter(62, "theta_start", Radian, DEG, (0.0, FOUR_PI), "Crank angle at the start time, 0 = firing TDC", |p| {
        &mut p.theta_start
    });
    t.parameter(63, "engine.bore", Metre, MM, (0.02, 0.5), "Cylinder bore, also the rings' outer diameter", |p| {
        &mut p.engine.bore
    });
    t.parameter(64, "engine.stroke", Metre, MM, (0.02, 0.6), "Piston stroke (crank radius is half)", |p| {
        &mut p.engine.stroke
    });
    t.parameter(65, "engine.rod_length", Metre, MM, (0.03, 1.5), "Connecting rod length", |p| &mut p.engine.rod_length);
    t.parameter(66, "engine.pin_offset", Metre, MM, (-0.01, 0.01), "Piston pin offset from the cylinder axis", |p| {
        &mut p.engine.pin_offset
    });
    t.parameter(
        67,
        "engine.compression_ratio",
        Dimensionless,
        None,
        (2.0, 40.0),
        "Geometric compression ratio (for the trapped mass)",
        |p| &mut p.engine.compression_ratio,
    );
    t.parameter(
        68,
        "engine.ivc_angle",
        Radian,
        DEG,
        (0.0, FOUR_PI),
        "Crank angle of inlet valve closing, where the trapped mass is taken",
        |p| &mut p.engine.inlet_valve_closing,
    );
    t.parameter(69, "engine.T_ivc", Kelvin, None, (200.0, 600.0), "Charge temperature at inlet valve closing", |p| {
        &mut p.engine.charge_temperature_at_ivc
    });
    // Were parameters before they became inputs: their value references stay where they were.
    t.input(
        70,
        CrankcaseGasTemperature,
        Kelvin,
        None,
        CrankcaseGasTemperature.range(),
        "Crankcase gas temperature, for the volumetric blow-by",
    );
    t.input(
        71,
        LandTemperature,
        Kelvin,
        None,
        LandTemperature.range(),
        "Piston land temperature: land and groove gas is isothermal at it (held over a step; follows the engine's warm-up)",
    );
    t.parameter(72, "land2.volume", CubicMetre, CM3, (1e-9, 1e-4), "Second-land gas volume", |p| {
        &mut p.engine.land2_volume
    });
    t.parameter(73, "land3.volume", CubicMetre, CM3, (1e-9, 1e-4), "Third-land gas volume", |p| {
        &mut p.engine.land3_volume
    });
    // Added with the starved inlet (issue 13), hence the numbers.
    t.parameter(
        173,
        "land2.height",
        Metre,
        MM,
        (1e-4, 0.05),
        "Axial height of the second land, groove 1 to groove 2: sets where ring 2 meets the oil ring 1 left on the liner",
        |p| &mut p.engine.land2_height,
    );
    t.parameter(
        174,
        "land3.height",
        Metre,
        MM,
        (1e-4, 0.05),
        "Axial height of the third land, groove 2 to groove 3",
        |p| &mut p.engine.land3_height,
    );
    t.parameter(
        171,
        "oil.starved_inlet",
        Dimensionless,
        None,
        (0.0, 1.0),
        "1 = each ring's inlet is fed by the oil film the rings leave on the liner (starved, the default); 0 = every inlet fully flooded",
        |p| &mut p.oil.starved_inlet,
    );
    t.parameter(
        172,
        "oil.supply_film",
        Metre,
        UM,
        (1e-8, 1e-3),
        "Oil film on the liner below the pack (skirt and splash): the oil ring's inlet on its down-stroke, and the whole liner's film at the start",
        |p| &mut p.oil.supply_film,
    );
    t.parameter(
        182,
        "oil.approach_squeeze_share",
        Dimensionless,
        None,
        (0.0, 1.0),
        "Share of full-film squeeze resistance blended into an approaching running-face film, times the approach's share of the motion: a regularisation of the cavitated diverging wedge (a taper on its down-stroke), 0.3",
        |p| &mut p.oil.approach_squeeze_share,
    );
    t.parameter(
        183,
        "oil.flank_layer_seals",
        Dimensionless,
        None,
        (0.0, 1.0),
        "1 = each flank's oil layer takes its part of the flank gap and gas passes only what is left (at least gas.flank_leak_gap); 0 = gas passes the whole gap (the default)",
        |p| &mut p.oil.flank_layer_seals,
    );
    // Added with the ring's conformability (issue 14), hence the numbers.
    for (m, &k) in DISTORTION_ORDERS.iter().enumerate() {
        let what = if k == 0 {
            "a uniformly larger bore, which opens each ring's end gap by 2 pi A_0 (negative: smaller)".to_string()
        } else {
            format!("the bore's radius is larger by A_{k} cos({k} (phi - phi_{k})) around the circumference, uniform along the stroke; light-tight gaps open where a ring cannot follow it")
        };
        t.parameter(
            [184, 185, 187, 189][m],
            format!("bore.distortion{k}.amplitude"),
            Metre,
            UM,
            (-1e-3, 1e-3),
            format!("Radial amplitude A_{k} of the bore's order-{k} distortion: {what}; 0 = round (the default)"),
            move |p| &mut p.bore.distortion_amplitude[m],
        );
        if k > 0 {
            t.parameter(
                [186, 188, 190][m - 1],
                format!("bore.distortion{k}.phase"),
                Radian,
                DEG,
                (-FOUR_PI, FOUR_PI),
                format!("Phase phi_{k} of the bore's order-{k} distortion, the angle of its first maximum: the rings are closed in the model, so only its difference from the other orders' phases matters"),
                move |p| &mut p.bore.distortion_phase[m - 1],
            );
        }
    }
    // Added with the piston's secondary motion (issue 14), hence the numbers.
    t.parameter(
        197,
        "piston.secondary_motion",
        Dimensionless,
        None,
        (0.0, 1.0),
        "1 = the piston's lateral motion and tilt are integrated beside the rings (outputs piston.* and skirt.*; the rings do not feel them yet); 0 = not (the default)",
        |p| &mut p.piston.secondary_motion,
    );
    t.parameter(198, "piston.mass", Kilogram, None, (1e-3, 100.0), "Piston mass without its pin", |p| {
        &mut p.piston.mass
    });
    t.parameter(199, "piston.pin_mass", Kilogram, None, (0.0, 50.0), "Piston pin mass", |p| &mut p.piston.pin_mass);
    t.parameter(
        200,
        "piston.inertia",
        KilogramSquareMetre,
        None,
        (1e-8, 10.0),
        "Piston's moment of inertia about its centre of gravity, for tilting about the pin's axis",
        |p| &mut p.piston.inertia,
    );
    t.parameter(201, "piston.skirt_length", Metre, MM, (1e-3, 0.5), "Skirt length", |p| &mut p.piston.skirt_length);
    t.parameter(202, "piston.pin_height", Metre, MM, (0.0, 0.5), "Pin axis height above the skirt's lower edge", |p| {
        &mut p.piston.pin_height
    });
    t.parameter(
        203,
        "piston.gravity_height",
        Metre,
        MM,
        (0.0, 0.5),
        "Height of the piston's centre of gravity above the skirt's lower edge",
        |p| &mut p.piston.gravity_height,
    );
    t.parameter(
        204,
        "piston.gravity_offset",
        Metre,
        MM,
        (-0.01, 0.01),
        "Lateral offset of the piston's centre of gravity from the cylinder axis, in the sense of engine.pin_offset",
        |p| &mut p.piston.gravity_offset,
    );
    t.parameter(
        205,
        "skirt.clearance",
        Metre,
        UM,
        (1e-6, 1e-3),
        "Radial clearance between skirt and liner, hot, at the skirt's mid-height (its widest)",
        |p| &mut p.piston.clearance,
    );
    t.parameter(215, "skirt.barrel", Metre, UM, (0.0, 2e-4), "The skirt profile's barrel: how much further from the liner the skirt's edges are than its mid-height (parabolic)", |p| {
        &mut p.piston.barrel
    });
    t.parameter(
        206,
        "skirt.half_arc",
        Radian,
        DEG,
        (0.05, 1.5),
        "Half the angle each of the skirt's two arcs spans about the thrust and anti-thrust sides",
        |p| &mut p.piston.half_arc,
    );
    t.parameter(207, "skirt.sigma", Metre, UM, (1e-8, 1e-4), "Composite roughness of skirt and liner", |p| {
        &mut p.piston.roughness
    });
    t.parameter(
        208,
        "skirt.E",
        Pascal,
        None,
        (1e9, 1e12),
        "Young's modulus of the skirt (the liner's is contact.E_liner)",
        |p| &mut p.piston.modulus,
    );
    for i in 0..RING_COUNT {
        let n = i + 1;
        t.parameter(
            [74, 86, 98][i],
            format!("groove{n}.volume"),
            CubicMetre,
            CM3,
            (1e-9, 1e-4),
            format!("Free gas volume of the groove behind ring {n}"),
            move |p| &mut p.rings[i].groove_volume,
        );
        t.parameter(
            [75, 87, 99][i],
            format!("ring{n}.axial_height"),
            Metre,
            MM,
            (0.3e-3, 10e-3),
            format!("Ring {n} axial height"),
            move |p| &mut p.rings[i].axial_height,
        );
        t.parameter(
            [76, 88, 100][i],
            format!("ring{n}.radial_width"),
            Metre,
            MM,
            (0.3e-3, 10e-3),
            format!("Ring {n} radial width (= radial flank length)"),
            move |p| &mut p.rings[i].radial_width,
        );
        t.parameter(
            [77, 89, 101][i],
            format!("ring{n}.end_gap"),
            Metre,
            MM,
            (1e-6, 5e-3),
            format!("Ring {n} end gap in the running bore"),
            move |p| &mut p.rings[i].end_gap,
        );
        t.parameter(
            [78, 90, 102][i],
            format!("ring{n}.gap_depth"),
            Metre,
            MM,
            (1e-6, 5e-3),
            format!("Ring {n} radial depth of the end-gap flow area"),
            move |p| &mut p.rings[i].gap_depth,
        );
        t.parameter(
            [156, 157, 158][i],
            format!("ring{n}.land_clearance"),
            Metre,
            MM,
            (0.0, 5e-3),
            format!("Ring {n} radial clearance between the piston land and the liner: the ring's overhang, whose flanks see the land pressures"),
            move |p| &mut p.rings[i].land_clearance,
        );
        t.parameter(
            [79, 91, 103][i],
            format!("ring{n}.groove_clearance"),
            Metre,
            UM,
            (5e-6, 1e-3),
            format!("Ring {n} axial clearance in its groove"),
            move |p| &mut p.rings[i].groove_clearance,
        );
        t.parameter(
            [80, 92, 104][i],
            format!("ring{n}.static_twist"),
            Radian,
            DEG,
            (-0.05, 0.05),
            format!("Ring {n} static twist, positive = inner diameter up"),
            move |p| &mut p.rings[i].static_twist,
        );
        t.parameter(
            [81, 93, 105][i],
            format!("ring{n}.mass"),
            Kilogram,
            Some("g"),
            (0.0, 1.0),
            format!("Ring {n} mass; 0 = from geometry and contact.ring_density"),
            move |p| &mut p.rings[i].mass,
        );
        t.parameter(
            [82, 94, 106][i],
            format!("ring{n}.tangential_force"),
            Newton,
            None,
            (0.0, 1000.0),
            format!("Ring {n} tangential force; > 0 sets the elastic pressure 2 F_t / (D h_ax), 0 = from the free gap"),
            move |p| &mut p.rings[i].tangential_force,
        );
        t.parameter(
            [83, 95, 107][i],
            format!("ring{n}.free_gap"),
            Metre,
            MM,
            (0.0, 0.1),
            format!("Ring {n} free gap minus closed gap, for the elastic pressure (Eqs. 29-30)"),
            move |p| &mut p.rings[i].free_gap,
        );
        match i {
            0 => t.parameter(
                84,
                "ring1.crown_height".to_string(),
                Metre,
                UM,
                (0.0, 1e-4),
                "Ring 1 barrel face: crown height over the face width".to_string(),
                |p| &mut p.rings[0].crown_height,
            ),
            1 => t.parameter(
                96,
                "ring2.taper_angle".to_string(),
                Radian,
                DEG,
                (0.0, 0.05),
                "Ring 2 taper face angle, gap growing towards the upper edge".to_string(),
                |p| &mut p.rings[1].taper_angle,
            ),
            _ => t.parameter(
                108,
                "ring3.rail_width".to_string(),
                Metre,
                MM,
                (1e-5, 5e-3),
                "Ring 3 width of each of its two rails".to_string(),
                |p| &mut p.rings[2].rail_width,
            ),
        }
        t.parameter(
            [85, 97, 109][i],
            format!("ring{n}.flank_oil_layer"),
            Metre,
            UM,
            (1e-8, 1e-2),
            format!("Oil layer on ring {n}'s flanks; the squeeze film acts below this gap"),
            move |p| &mut p.rings[i].flank_oil_layer,
        );
    }
    t.parameter(
        110,
        "gas.R",
        JoulePerKilogramKelvin,
        None,
        (50.0, 5000.0),
        "Specific gas constant of the blow-by gas",
        |p| &mut p.gas.gas_constant,
    );
    t.parameter(111, "gas.gamma", Dimensionless, None, (1.01, 1.7), "Ratio of specific heats", |p| {
        &mut p.gas.heat_capacity_ratio
    });
    t.parameter(112, "gas.mu0", PascalSecond, None, (1e-6, 1e-4), "Sutherland reference viscosity", |p| {
        &mut p.gas.sutherland_viscosity
    });
    t.parameter(113, "gas.T0", Kelvin, None, (100.0, 500.0), "Sutherland reference temperature", |p| {
        &mut p.gas.sutherland_temperature
    });
    t.parameter(114, "gas.S", Kelvin, None, (1.0, 1000.0), "Sutherland constant", |p| &mut p.gas.sutherland_constant);
    t.parameter(
        115,
        "gas.flank_leak_gap",
        Metre,
        UM,
        (1e-9, 1e-5),
        "Smallest flank gap for leakage (composite flank roughness)",
        |p| &mut p.gas.flank_leak_gap,
    );
    t.parameter(116, "oil.eta0", PascalSecond, Some("mPa.s"), (1e-4, 10.0), "Oil viscosity at oil.T0", |p| {
        &mut p.oil.reference_viscosity
    });
    t.parameter(117, "oil.T0", Kelvin, None, (250.0, 450.0), "Reference temperature of the oil properties", |p| {
        &mut p.oil.reference_temperature
    });
    t.parameter(118, "oil.beta0", PerKelvin, None, (1e-4, 1.0), "Roelands temperature-viscosity coefficient", |p| {
        &mut p.oil.temperature_viscosity_coefficient
    });
    t.parameter(119, "oil.alpha0", PerPascal, None, (0.0, 1e-7), "Pressure-viscosity coefficient", |p| {
        &mut p.oil.pressure_viscosity_coefficient
    });
    // The oil density (Dowson-Higginson, paper Eq. 1) entered nothing: the paper's Reynolds
    // equation (Eq. 18) is incompressible and no other part of its model uses it
    // (`src/model/oil.rs`).
    t.retire(120, "oil.rho0", DENSITY_RETIRED);
    t.retire(121, "oil.thermal_expansion", DENSITY_RETIRED);
    t.parameter(
        122,
        "contact.sigma",
        Metre,
        UM,
        (1e-9, 1e-5),
        "Composite RMS roughness of the Greenwood-Tripp contact",
        |p| &mut p.contact.roughness,
    );
    t.parameter(
        123,
        "contact.sigma_beta_xi",
        Dimensionless,
        None,
        (1e-4, 1.0),
        "Roughness parameter sigma beta xi",
        |p| &mut p.contact.roughness_density,
    );
    t.parameter(
        124,
        "contact.sigma_over_beta",
        Dimensionless,
        None,
        (1e-6, 1.0),
        "Asperity slope parameter sigma/beta",
        |p| &mut p.contact.asperity_slope,
    );
    t.parameter(125, "contact.E_ring", Pascal, None, (1e9, 1e12), "Young's modulus of the rings", |p| {
        &mut p.contact.ring_modulus
    });
    t.parameter(126, "contact.E_liner", Pascal, None, (1e9, 1e12), "Young's modulus of the liner", |p| {
        &mut p.contact.liner_modulus
    });
    t.parameter(127, "contact.nu_ring", Dimensionless, None, (0.0, 0.5), "Poisson ratio of the rings", |p| {
        &mut p.contact.ring_poisson
    });
    t.parameter(128, "contact.nu_liner", Dimensionless, None, (0.0, 0.5), "Poisson ratio of the liner", |p| {
        &mut p.contact.liner_poisson
    });
    t.parameter(
        129,
        "contact.rho_ring",
        KilogramPerCubicMetre,
        None,
        (1000.0, 25000.0),
        "Ring material density",
        |p| &mut p.contact.ring_density,
    );
    t.parameter(
        130,
        "contact.penalty_factor",
        Dimensionless,
        None,
        (1.0, 1e4),
        "Flank hard-stop stiffness below zero gap, in Greenwood-Tripp slopes at contact",
        |p| &mut p.contact.penalty_factor,
    );
    t.parameter(
        131,
        "contact.tau0",
        Pascal,
        Some("MPa"),
        (0.0, 1e9),
        "Limiting shear stress of the boundary film (Eq. 20)",
        |p| &mut p.contact.limiting_shear_stress,
    );
    t.parameter(
        181,
        "contact.lambda_bound",
        Dimensionless,
        None,
        (0.0, 4.0),
        "Film over composite roughness that the running-face film does not go below (Greenwood-Tripp's validity, 0.5): from 1.1 times it the asperity load rises steeply, and it diverges at it, instead of the model being extrapolated; 0 = Greenwood-Tripp continued to zero gap",
        |p| &mut p.contact.lambda_bound,
    );
    t.parameter(132, "contact.zeta", Dimensionless, None, (0.0, 1.0), "Asperity friction coefficient (Eq. 20)", |p| {
        &mut p.contact.asperity_friction_coefficient
    });
    t.parameter(
        133,
        "solver.order",
        Dimensionless,
        None,
        (2.0, 3.0),
        "Integration method by its order: 2 = two-stage Rosenbrock (ROS2S, the default), 3 = ROS34PW2 (for tight tolerances)",
        |p| &mut p.solver.order,
    );
    t.parameter(
        134,
        "solver.relative_tolerance",
        Dimensionless,
        None,
        (1e-10, 0.1),
        "Relative tolerance of the integrator's local error",
        |p| &mut p.solver.relative_tolerance,
    );
    t.parameter(
        135,
        "solver.absolute_tolerance_factor",
        Dimensionless,
        None,
        (1e-12, 0.1),
        "Absolute tolerance as a fraction of each state's typical size",
        |p| &mut p.solver.absolute_tolerance_factor,
    );
    t.parameter(136, "solver.max_step", Second, None, (1e-9, 1.0), "Largest internal step", |p| &mut p.solver.max_step);
    t.parameter(
        137,
        "solver.jacobian_reuse_error",
        Dimensionless,
        None,
        (0.0, 1e3),
        "Keep the Jacobian for the next step only while the error norm is below this and the regime (contacts, directions) is unchanged (0 = a fresh one every step)",
        |p| &mut p.solver.jacobian_reuse_error,
    );
    t.parameter(
        216,
        "solver.held_input_extrapolation",
        Dimensionless,
        None,
        (0.0, 1.0),
        "1 = a cylinder or crankcase pressure given without its derivative is continued over the step along the line through its last two communication points' values (over steps of up to 3 crank degrees and twice the previous step; the default); 0 = held over the step",
        |p| &mut p.solver.held_input_extrapolation,
    );
}
