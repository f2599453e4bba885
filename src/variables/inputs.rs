//! The inputs, declared first (value references 0 to 3). Two more inputs, once
//! parameters, are declared among the parameters, where their numbers were.

use super::units::*;
use super::TableBuilder;
use crate::cosim::simulation::Input;

pub(super) fn declare(t: &mut TableBuilder) {
    use Input::*;
    use Unit::*;
    t.input(
        0,
        CylinderPressure,
        Pascal,
        BAR,
        CylinderPressure.range(),
        "Cylinder pressure above ring 1 (absolute); the top-land crevice is at this pressure",
    );
    t.input(
        1,
        CrankSpeed,
        RadianPerSecond,
        Some("rpm"),
        CrankSpeed.range(),
        "Crank speed; the crank angle theta is integrated from it",
    );
    t.input(2, CrankcasePressure, Pascal, BAR, CrankcasePressure.range(), "Crankcase pressure below ring 3 (absolute)");
    t.input(
        3,
        LinerTemperature,
        Kelvin,
        None,
        LinerTemperature.range(),
        "Liner temperature; oil properties are taken at it",
    );
}
