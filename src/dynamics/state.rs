//! The state vector of the first-order system: eight coordinates of Fig. 3 and their velocities.

use crate::contact::BearingDeflection;

/// Number of coordinates (Γ_1, Γ_p, Γ_g, Γ_2, δ_p,x, δ_p,y, δ_g,x, δ_g,y).
pub const COORDINATES: usize = 8;
/// Length of the first-order state (coordinates, then velocities).
pub const STATE_LEN: usize = 2 * COORDINATES;

/// Index of each coordinate in [`State::q`]/[`State::v`].
pub mod idx {
    pub const GAMMA_1: usize = 0;
    pub const GAMMA_P: usize = 1;
    pub const GAMMA_G: usize = 2;
    pub const GAMMA_2: usize = 3;
    pub const PINION_X: usize = 4;
    pub const PINION_Y: usize = 5;
    pub const GEAR_X: usize = 6;
    pub const GEAR_Y: usize = 7;
    /// Names, in index order, for error messages.
    pub const NAMES: [&str; super::COORDINATES] = [
        "Γ_1", "Γ_p", "Γ_g", "Γ_2", "δ_p,x", "δ_p,y", "δ_g,x", "δ_g,y",
    ];
}

/// State of the gear train: rotations [rad], bearing deflections [m] (bearing frames, see
/// [`crate::dynamics`]) and their time derivatives. Stored as one flat array `y = [q, q̇]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct State {
    pub y: [f64; STATE_LEN],
}

impl State {
    /// Coordinate `i` (see [`idx`]).
    pub fn q(&self, i: usize) -> f64 {
        self.y[i]
    }
    /// Velocity of coordinate `i`.
    pub fn v(&self, i: usize) -> f64 {
        self.y[COORDINATES + i]
    }
    pub fn set_q(&mut self, i: usize, value: f64) {
        self.y[i] = value;
    }
    pub fn set_v(&mut self, i: usize, value: f64) {
        self.y[COORDINATES + i] = value;
    }
    /// The bearing deflections δ_p,x, δ_p,y, δ_g,x, δ_g,y.
    pub fn deflection(&self) -> BearingDeflection {
        BearingDeflection {
            pinion_x: self.y[idx::PINION_X],
            pinion_y: self.y[idx::PINION_Y],
            gear_x: self.y[idx::GEAR_X],
            gear_y: self.y[idx::GEAR_Y],
        }
    }
    /// Their rates δ̇.
    pub fn deflection_rate(&self) -> BearingDeflection {
        BearingDeflection {
            pinion_x: self.v(idx::PINION_X),
            pinion_y: self.v(idx::PINION_Y),
            gear_x: self.v(idx::GEAR_X),
            gear_y: self.v(idx::GEAR_Y),
        }
    }
    /// First non-finite entry, as (name, is_velocity).
    pub fn first_non_finite(&self) -> Option<(&'static str, bool)> {
        self.y
            .iter()
            .position(|x| !x.is_finite())
            .map(|i| (idx::NAMES[i % COORDINATES], i >= COORDINATES))
    }
}
