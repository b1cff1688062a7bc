//! The bearing forces of eqs 39–40: the force each elastic bearing exerts on its gear, split
//! into the normal direction (along the unloaded line of action) and the frictional direction
//! (perpendicular to it), as the paper reports them.

use serde::{Deserialize, Serialize};

/// The force one bearing exerts on its gear [N], in the directions of eqs 39–40 with α = α_0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BearingForce {
    /// Along the unloaded line of action [N].
    pub normal: f64,
    /// Perpendicular to it, the direction the tooth friction acts in [N].
    pub frictional: f64,
}

impl BearingForce {
    /// The components of the bearing-frame force c δ + d δ̇ of a gear's bearing (x, y) [N],
    /// turned into the normal and frictional directions at the pressure angle `alpha0`; the
    /// force on the gear is the opposite of the bearing's spring and damper force.
    pub fn from_bearing_frame(force: [f64; 2], alpha0: f64) -> Self {
        let (s, c) = alpha0.sin_cos();
        Self {
            normal: -(force[0] * c - force[1] * s),
            frictional: -(force[0] * s + force[1] * c),
        }
    }
}

/// The forces of both bearings [N].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct BearingForces {
    pub pinion: BearingForce,
    pub gear: BearingForce,
}

impl BearingForces {
    /// The bearing forces of one force evaluation of the dynamics (eqs 39–40).
    pub fn of(forces: &super::Forces, alpha0: f64) -> Self {
        Self {
            pinion: BearingForce::from_bearing_frame(forces.bearing_force_pinion, alpha0),
            gear: BearingForce::from_bearing_frame(forces.bearing_force_gear, alpha0),
        }
    }

    /// (pinion normal, pinion frictional, gear normal, gear frictional), the order of the
    /// peak-to-peak values.
    pub fn components(&self) -> [f64; 4] {
        [
            self.pinion.normal,
            self.pinion.frictional,
            self.gear.normal,
            self.gear.frictional,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bearing_force_along_the_line_of_action_is_all_normal() {
        // The unit vector of the line of action at α_0 in the bearing frame is (cos α_0, −sin α_0);
        // a spring force along it pushes the gear the other way: normal −1, frictional 0.
        let a0 = 20f64.to_radians();
        let f = BearingForce::from_bearing_frame([a0.cos(), -a0.sin()], a0);
        assert!(
            (f.normal + 1.0).abs() < 1e-15 && f.frictional.abs() < 1e-15,
            "{f:?}"
        );
        // Perpendicular to it: all frictional.
        let f = BearingForce::from_bearing_frame([a0.sin(), a0.cos()], a0);
        assert!(
            f.normal.abs() < 1e-15 && (f.frictional + 1.0).abs() < 1e-15,
            "{f:?}"
        );
    }
}
