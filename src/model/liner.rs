//! The oil film on the liner (issue 13, item 4): what each ring's inlet sees in place of
//! a flooded one.
//!
//! A ring sliding over the liner meets the oil that the ring before it left there; it
//! passes what its film can carry and scrapes the rest. So the liner carries an oil film
//! `h_L(y)` along the bore, on [`LINER_CELLS`] cells over every height a ring can reach,
//! and every ring pass rewrites the cells it leaves behind:
//!
//! - **Reading** (the right-hand side): a ring's inlet is its leading edge, the upper one
//!   while the piston rises and the lower one while it falls; its inlet film is `h_L` there,
//!   linear between the cells' centres. Only the oil ring falling meets the crankcase side
//!   of the liner, which the skirt and the splash keep wet (an assumption): its inlet film
//!   is the supply parameter `oil.supply_film`, by default thicker than the rails' film,
//!   a flooded oil ring.
//! - **Writing** (at every accepted solver step's end, by the driver): the cells whose
//!   centres the ring's trailing edge crossed in the step take the film it leaves, the oil
//!   it passes over its minimum gap per unit of sliding, `min(h_L, phi_f h)` (linear along
//!   the cells between its values at the step's start and end): all of a
//!   starved inlet's oil passes, a flooded face passes its flooded flow `phi_f |U| h`
//!   ([`FaceTable::flooded_fill`]) and scrapes the rest, which leaves the model (no puddle
//!   is kept ahead of the ring, no oil is carried back over the lands). A step that
//!   crosses a dead centre writes everything between the trailing edges before and after,
//!   the cells the ring dwelt on.
//!
//! The starved ring's film (`crate::model::film`): the sliding speed that builds
//! hydrodynamic pressure is scaled by [`FaceTable::starvation`] at the fill ratio `h_L /
//! h`. The field changes only between steps, so within a step a ring's inlet film is a
//! function of time alone (the pin's height), continuous where the cells are, and its rate
//! enters the Jacobian's time column. The rings' positions on the piston are set by their
//! axial heights and the land heights between their grooves (`land2.height`,
//! `land3.height`); only the delay between one ring's pass and the next depends on them.
//!
//! [`FaceTable::flooded_fill`]: super::film::FaceTable::flooded_fill
//! [`FaceTable::starvation`]: super::film::FaceTable::starvation

use std::cell::Cell;

use super::kinematics::CrankGeometry;
use super::parameters::{ModelParameters, RING_COUNT};

/// Cells of the liner oil film: about 0.3 mm each on the reference engine, a tenth of a
/// ring's face.
pub const LINER_CELLS: usize = 256;
/// Cells beyond the highest and lowest heights a ring reaches.
const MARGIN_CELLS: f64 = 2.0;

/// The liner's oil film, cell by cell (m), lowest cell first: plain data for the
/// simulation state (chunks of 32, which serde takes as arrays).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinerFilm {
    pub chunks: [[f64; 32]; LINER_CELLS / 32],
}

impl LinerFilm {
    /// Every cell at `film` (m).
    pub fn uniform(film: f64) -> Self {
        Self { chunks: [[film; 32]; LINER_CELLS / 32] }
    }

    /// The cells as one slice.
    pub fn cells(&self) -> &[f64] {
        self.chunks.as_flattened()
    }

    pub fn cells_mut(&mut self) -> &mut [f64] {
        self.chunks.as_flattened_mut()
    }

    /// The cells shared between a right-hand side that reads them and the step observer
    /// that writes them between steps.
    pub fn shared(&mut self) -> &[Cell<f64>] {
        Cell::from_mut(self.cells_mut()).as_slice_of_cells()
    }
}

/// Where the cells lie and where each ring's edges are, from the crank and the rings'
/// heights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinerGrid {
    /// Height above the crank centre of the lowest cell's lower boundary (m).
    pub lowest: f64,
    /// Cell height (m).
    pub spacing: f64,
    /// Each ring's centre above the piston pin, up to a constant (m): ring 1 at 0.
    pub ring_offsets: [f64; RING_COUNT],
    /// Half of each ring's axial height (m).
    pub half_heights: [f64; RING_COUNT],
}

impl LinerGrid {
    pub fn new(parameters: &ModelParameters, crank: &CrankGeometry) -> Self {
        let [a1, a2, a3] = parameters.rings.each_ref().map(|ring| ring.axial_height);
        let engine = &parameters.engine;
        let ring2 = -(0.5 * a1 + engine.land2_height + 0.5 * a2);
        let ring_offsets = [0.0, ring2, ring2 - (0.5 * a2 + engine.land3_height + 0.5 * a3)];
        let half_heights = [0.5 * a1, 0.5 * a2, 0.5 * a3];
        let (r, l, offset) = (crank.crank_radius, crank.rod_length, crank.pin_offset);
        let top = crank.top_dead_centre_height() + ring_offsets[0] + half_heights[0];
        let bottom = ((l - r) * (l - r) - offset * offset).sqrt() + ring_offsets[2] - half_heights[2];
        let spacing = (top - bottom) / (LINER_CELLS as f64 - 2.0 * MARGIN_CELLS);
        Self { lowest: bottom - MARGIN_CELLS * spacing, spacing, ring_offsets, half_heights }
    }

    /// The narrowest land between two rings' facing edges (m): the travel over which a
    /// ring meets what the ring ahead of it laid.
    pub fn narrowest_land(&self) -> f64 {
        (0..RING_COUNT - 1)
            .map(|i| {
                let lower_edge = self.ring_offsets[i] - self.half_heights[i];
                lower_edge - (self.ring_offsets[i + 1] + self.half_heights[i + 1])
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Height of ring `i`'s leading edge (m) at pin height `pin` with the piston moving at
    /// `velocity` (up positive): its upper edge while rising.
    pub fn leading_edge(&self, i: usize, pin: f64, velocity: f64) -> f64 {
        let centre = pin + self.ring_offsets[i];
        if velocity >= 0.0 {
            centre + self.half_heights[i]
        } else {
            centre - self.half_heights[i]
        }
    }

    /// Height of ring `i`'s trailing edge (m).
    pub fn trailing_edge(&self, i: usize, pin: f64, velocity: f64) -> f64 {
        let centre = pin + self.ring_offsets[i];
        if velocity >= 0.0 {
            centre - self.half_heights[i]
        } else {
            centre + self.half_heights[i]
        }
    }

    /// The film at `height` (m) and its slope along the bore (1): linear between the
    /// cells' centres, held beyond the outer ones.
    pub fn film_at(&self, cells: &[Cell<f64>], height: f64) -> (f64, f64) {
        let position = (height - self.lowest) / self.spacing - 0.5;
        if !(position > 0.0) {
            return (cells[0].get(), 0.0);
        }
        if position >= (LINER_CELLS - 1) as f64 {
            return (cells[LINER_CELLS - 1].get(), 0.0);
        }
        let k = position as usize;
        let (low, high) = (cells[k].get(), cells[k + 1].get());
        (low + (position - k as f64) * (high - low), (high - low) / self.spacing)
    }

    /// Set every cell whose centre lies between heights `from.0` and `to.0` (either order,
    /// m) to the film linear between `from.1` there and `to.1` there (m).
    pub fn sweep(&self, cells: &[Cell<f64>], from: (f64, f64), to: (f64, f64)) {
        let (low, high) = if from.0 <= to.0 { (from, to) } else { (to, from) };
        // Cell k's centre is at lowest + (k + 1/2) spacing.
        let first = ((low.0 - self.lowest) / self.spacing - 0.5).ceil().max(0.0);
        let last = ((high.0 - self.lowest) / self.spacing - 0.5).floor().min((LINER_CELLS - 1) as f64);
        if !(first <= last) {
            return;
        }
        let span = high.0 - low.0;
        let slope = if span > 0.0 { (high.1 - low.1) / span } else { 0.0 };
        for k in first as usize..=last as usize {
            let centre = self.lowest + (k as f64 + 0.5) * self.spacing;
            cells[k].set(low.1 + slope * (centre - low.0));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> (LinerGrid, CrankGeometry) {
        let parameters = ModelParameters::default();
        let engine = &parameters.engine;
        let crank = CrankGeometry {
            crank_radius: 0.5 * engine.stroke,
            rod_length: engine.rod_length,
            pin_offset: engine.pin_offset,
        };
        (LinerGrid::new(&parameters, &crank), crank)
    }

    #[test]
    fn the_grid_covers_every_height_a_ring_edge_reaches() {
        let (grid, crank) = grid();
        let top = grid.lowest + LINER_CELLS as f64 * grid.spacing;
        for k in 0..720 {
            let pin = crank.pin_position((k as f64).to_radians()).height;
            for i in 0..RING_COUNT {
                for velocity in [1.0, -1.0] {
                    let edge = grid.leading_edge(i, pin, velocity);
                    assert!(edge > grid.lowest + grid.spacing && edge < top - grid.spacing, "ring {i} at {k} deg");
                }
            }
        }
        // Ring 2 sits a land and two half rings below ring 1.
        let defaults = ModelParameters::default();
        let expected = -(0.5 * defaults.rings[0].axial_height
            + defaults.engine.land2_height
            + 0.5 * defaults.rings[1].axial_height);
        assert!((grid.ring_offsets[1] - expected).abs() < 1e-15);
        // The lands between the rings' facing edges are the land heights.
        assert!((grid.narrowest_land() - defaults.engine.land2_height.min(defaults.engine.land3_height)).abs() < 1e-15);
    }

    #[test]
    fn a_sweep_writes_the_cells_it_crosses_and_reading_interpolates_them() {
        let (grid, _) = grid();
        let mut film = LinerFilm::uniform(5e-6);
        let cells = film.shared();
        let centre = |k: usize| grid.lowest + (k as f64 + 0.5) * grid.spacing;
        // From just above cell 20's centre down to just above cell 10's: cells 11..=20.
        grid.sweep(cells, (centre(20) + 1e-9, 1e-6), (centre(10) + 1e-9, 1e-6));
        assert_eq!(cells[10].get(), 5e-6);
        assert!((11..=20).all(|k| cells[k].get() == 1e-6));
        assert_eq!(cells[21].get(), 5e-6);
        // A film that changes along the sweep is laid linear in height: from 2 um at cell
        // 40's centre to 4 um at cell 50's, 3 um at cell 45's.
        grid.sweep(cells, (centre(40), 2e-6), (centre(50), 4e-6));
        assert!((cells[45].get() - 3e-6).abs() < 1e-18, "{}", cells[45].get());
        assert!((cells[41].get() - 2.2e-6).abs() < 1e-18 && (cells[49].get() - 3.8e-6).abs() < 1e-18);
        // Half-way between cells 10 and 11: the mean, with the slope between them.
        let (value, slope) = grid.film_at(cells, 0.5 * (centre(10) + centre(11)));
        assert!((value - 3e-6).abs() < 1e-18);
        assert!((slope - (1e-6 - 5e-6) / grid.spacing).abs() < 1e-12);
        // Beyond the ends: held.
        assert_eq!(grid.film_at(cells, grid.lowest - 1.0), (5e-6, 0.0));
    }
}
