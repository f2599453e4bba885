//! The outputs, declared after the inputs: kinematics, pressures, each ring, blow-by and
//! its relatives, friction.

use super::units::*;
use super::TableBuilder;
use crate::cosim::simulation::{Input, FOUR_PI};
use crate::model::pack::FILM_GAP;
use crate::model::parameters::RING_COUNT;

pub(super) fn declare(t: &mut TableBuilder) {
    use Input::*;
    use Unit::*;
    // Outputs: kinematics.
    t.output("theta", Radian, DEG, "Crank angle in [0, 4 pi), 0 = firing TDC", &[], |c| {
        c.evaluation.theta.rem_euclid(FOUR_PI)
    });
    t.output("piston.y", Metre, MM, "Piston pin height above the crank centre", &[], |c| c.evaluation.piston_position);
    t.output("piston.v", MetrePerSecond, None, "Piston velocity, positive towards the head", &[CrankSpeed], |c| {
        c.evaluation.piston_velocity
    });
    t.output("piston.a", MetrePerSecondSquared, None, "Piston acceleration", &[CrankSpeed], |c| {
        c.evaluation.piston_acceleration
    });
    // Pressures.
    t.output(
        "land2.p",
        Pascal,
        BAR,
        "Second-land pressure (between rings 1 and 2; the paper's location 1)",
        &[LandTemperature],
        |c| c.evaluation.pressures[1],
    );
    t.output(
        "land3.p",
        Pascal,
        BAR,
        "Third-land pressure (between rings 2 and 3; the paper's location 2)",
        &[LandTemperature],
        |c| c.evaluation.pressures[3],
    );
    for i in 0..RING_COUNT {
        t.output(
            format!("groove{}.p", i + 1),
            Pascal,
            BAR,
            format!("Gas pressure in the groove behind ring {}", i + 1),
            &[LandTemperature],
            move |c| c.evaluation.pressures[2 * i],
        );
    }
    // Rings.
    for i in 0..RING_COUNT {
        let n = i + 1;
        // A ring's twist follows its gas moment (the pressures at its edges) and its friction
        // (piston speed, oil viscosity) at once, and its sealing-edge gaps with it.
        let twist_inputs: &'static [Input] = match i {
            0 => &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
            2 => &[CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature],
            _ => &[CrankSpeed, LinerTemperature, LandTemperature],
        };
        t.output(
            format!("ring{n}.lift"),
            Dimensionless,
            None,
            format!("Ring {n} normalised lift z/c: 0 on the lower groove flank, 1 on the upper"),
            &[],
            move |c| c.simulation.ring_lift(i) / c.simulation.parameters.rings[i].groove_clearance,
        );
        t.output(
            format!("ring{n}.z"),
            Metre,
            UM,
            format!("Ring {n} axial lift in its groove, clamped to [0, c]"),
            &[],
            move |c| c.simulation.ring_lift(i),
        );
        t.output(
            format!("ring{n}.lift_ID"),
            Dimensionless,
            None,
            format!("Ring {n} inner-edge lift over c, z + (a/2) psi"),
            twist_inputs,
            move |c| {
                c.simulation.ring_edge_lifts(i, c.evaluation).0 / c.simulation.parameters.rings[i].groove_clearance
            },
        );
        t.output(
            format!("ring{n}.lift_OD"),
            Dimensionless,
            None,
            format!("Ring {n} outer-edge lift over c, z - (a/2) psi"),
            twist_inputs,
            move |c| {
                c.simulation.ring_edge_lifts(i, c.evaluation).1 / c.simulation.parameters.rings[i].groove_clearance
            },
        );
        t.output(
            format!("ring{n}.twist"),
            Radian,
            DEG,
            format!("Ring {n} twist, positive = inner diameter up (quasi-static moment balance)"),
            twist_inputs,
            move |c| c.evaluation.rings[i].twist,
        );
        t.output(
            format!("ring{n}.F_friction"),
            Newton,
            None,
            format!("Ring-liner friction force on ring {n}, up positive (against the piston's motion)"),
            // The piston speed, the oil viscosity and the gas pressures at the face's edges.
            match i {
                0 => &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
                2 => &[CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature],
                _ => &[CrankSpeed, LinerTemperature, LandTemperature],
            },
            move |c| c.evaluation.rings[i].friction_force,
        );
        t.output(
            format!("ring{n}.h_film"),
            Metre,
            UM,
            format!("Minimum oil film thickness between ring {n}'s face and the liner"),
            &[],
            move |c| c.simulation.state.integrator.core[FILM_GAP[i]],
        );
        t.output(
            format!("ring{n}.W_asperity"),
            Newton,
            None,
            format!("Asperity contact load between ring {n}'s face and the liner (Greenwood-Tripp)"),
            &[],
            move |c| c.evaluation.rings[i].film.asperity_load * c.simulation.constants.circumference,
        );
        let both: &'static [Input] = match i {
            0 => &[CylinderPressure, LandTemperature],
            2 => &[CrankcasePressure, LandTemperature],
            _ => &[LandTemperature],
        };
        t.output(
            format!("ring{n}.mdot_gap"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow through ring {n}'s end gap, positive downward (a sample at the communication point: for mass balances use ring{n}.mdot_gap_mean)"),
            both,
            move |c| c.evaluation.rings[i].end_gap_flow,
        );
        t.output(
            format!("ring{n}.mdot_flank"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow from groove {n} over ring {n}'s lower flank, positive downward (a sample at the communication point: for mass balances use ring{n}.mdot_flank_mean)"),
            twist_inputs,
            move |c| c.evaluation.rings[i].lower_flank_flow,
        );
        t.output(
            format!("ring{n}.mdot_upper_flank"),
            KilogramPerSecond,
            Some("g/s"),
            format!("Mass flow over ring {n}'s upper flank into groove {n}, positive downward (a sample at the communication point: for mass balances use ring{n}.mdot_upper_flank_mean)"),
            twist_inputs,
            move |c| c.evaluation.rings[i].upper_flank_flow,
        );
    }
    // Blow-by and its relatives.
    t.output(
        "blowby.mdot",
        KilogramPerSecond,
        Some("g/s"),
        "Blow-by mass flow into the crankcase (ring 3 end gap and lower flank) (a sample at the communication point: for mass balances use blowby.mdot_mean)",
        &[CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature],
        |c| c.evaluation.blowby_flow(),
    );
    t.output("blowby.mass", Kilogram, Some("mg"), "Blow-by mass since the start", &[], |c| {
        c.simulation.state.integrator.quadrature[crate::model::pack::BLOWBY_MASS]
    });
    t.output(
        "blowby.per_cycle",
        KilogramPerCycle,
        Some("mg/cycle"),
        "Blow-by over the last completed 720-degree cycle (0 until one is complete)",
        &[],
        |c| c.simulation.state.last_cycle.map_or(0.0, |cycle| cycle.blowby),
    );
    t.output(
        "blowby.Vdot",
        CubicMetrePerSecond,
        Some("L/min"),
        "Volumetric blow-by at crankcase conditions (the current p_crankcase and engine.T_crankcase), averaged over the last completed cycle (0 until one is complete, and at a crankcase pressure too low for a finite volume)",
        &[CrankcasePressure, CrankcaseGasTemperature],
        |c| c.simulation.volumetric_blowby(),
    );
    t.output(
        "blowby.fraction",
        Dimensionless,
        Some("%"),
        "Last cycle's blow-by over the mass trapped at inlet valve closing (0 until both are known)",
        &[],
        |c| c.simulation.blowby_fraction(),
    );
    t.output(
        "blowback.mdot",
        KilogramPerSecond,
        Some("g/s"),
        "Reverse blow-by: gas leaving land 2 upward through ring 1's end gap and lower flank (a sample at the communication point: for mass balances use blowback.mdot_mean)",
        &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
        |c| c.evaluation.blowback_flow(),
    );
    t.output(
        "blowback.per_cycle",
        KilogramPerCycle,
        Some("mg/cycle"),
        "Reverse blow-by over the last completed cycle",
        &[],
        |c| c.simulation.state.last_cycle.map_or(0.0, |cycle| cycle.blowback),
    );
    t.output(
        "crevice.mdot_return",
        KilogramPerSecond,
        Some("g/s"),
        "Groove-1 gas returning to the cylinder over ring 1's upper flank (a sample at the communication point: for mass balances use crevice.mdot_return_mean)",
        &[CylinderPressure, CrankSpeed, LinerTemperature, LandTemperature],
        |c| c.evaluation.crevice_return_flow(),
    );
    t.output(
        "crevice.per_cycle",
        KilogramPerCycle,
        Some("mg/cycle"),
        "Crevice return over the last completed cycle",
        &[],
        |c| c.simulation.state.last_cycle.map_or(0.0, |cycle| cycle.crevice_return),
    );
    t.output(
        "cylinder.outflow_mass",
        Kilogram,
        Some("mg"),
        "Net gas mass that left the cylinder into the ring pack since the start",
        &[],
        |c| c.simulation.state.integrator.quadrature[crate::model::pack::CYLINDER_OUTFLOW],
    );
    t.output("pack.stored_mass", Kilogram, Some("mg"), "Gas mass stored in the grooves and lands", &[], |c| {
        c.simulation.stored_mass()
    });
    t.output(
        "engine.trapped_mass",
        Kilogram,
        Some("g"),
        "Cylinder mass at the last inlet valve closing, from p_cyl there (0 before the first)",
        &[],
        |c| c.simulation.state.trapped_mass,
    );
    let every_input: &'static [Input] =
        &[CylinderPressure, CrankSpeed, CrankcasePressure, LinerTemperature, LandTemperature];
    t.output("friction.F", Newton, None, "Ring-pack friction force on the rings, up positive", every_input, |c| {
        c.evaluation.friction_force()
    });
    t.output(
        "friction.power",
        Watt,
        None,
        "Power the piston spends against ring-pack friction, -F v",
        every_input,
        |c| c.evaluation.friction_power(),
    );
    t.output(
        "friction.fmep",
        Pascal,
        BAR,
        "Ring-pack friction mean effective pressure over the last completed cycle (0 until one is complete)",
        &[],
        |c| c.simulation.friction_mean_effective_pressure(),
    );
    t.output(
        "oil.eta",
        PascalSecond,
        Some("mPa.s"),
        "Oil viscosity at the liner temperature (Roelands, zero gauge pressure)",
        &[LinerTemperature],
        |c| c.simulation.oil_viscosity(),
    );
}
