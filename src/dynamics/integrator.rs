//! Classical fixed-step fourth-order Runge–Kutta for the first-order system of
//! [`super::GearTrain`] (the paper: "solved by using the Runge–Kutta method").

use super::equations::{Forces, GearTrain};
use super::state::{State, STATE_LEN};
use crate::error::{Error, Result};

/// RK4 stepper with its stage buffers (no allocation per step).
#[derive(Debug, Clone, Default)]
pub struct Rk4 {
    k1: State,
    k2: State,
    k3: State,
    k4: State,
    tmp: State,
}

impl Rk4 {
    pub fn new() -> Self {
        Self::default()
    }

    /// Advances `y` from `t` to `t + dt` in place. A non-finite state afterwards is an
    /// [`Error::NonFinite`] naming the coordinate, the time and the pinion angle.
    pub fn step(
        &mut self,
        train: &mut GearTrain<'_>,
        t: f64,
        dt: f64,
        y: &mut State,
    ) -> Result<()> {
        self.step_observed(train, t, dt, y, |_| {})
    }

    /// As [`Self::step`], calling `observe` with the forces at the start of the step (t, y)
    /// right after the first stage has evaluated them (sampling costs no extra evaluation).
    pub fn step_observed(
        &mut self,
        train: &mut GearTrain<'_>,
        t: f64,
        dt: f64,
        y: &mut State,
        mut observe: impl FnMut(&Forces),
    ) -> Result<()> {
        train.derivative(t, y, &mut self.k1)?;
        observe(train.forces());
        let k1 = self.k1;
        self.step_from(train, t, dt, y, &k1)
    }

    /// As [`Self::step`], with the first stage k1 = f(t, y) already evaluated (by the caller,
    /// e.g. as the end of the previous step): evaluates stages 2–4 only.
    pub fn step_from(
        &mut self,
        train: &mut GearTrain<'_>,
        t: f64,
        dt: f64,
        y: &mut State,
        k1: &State,
    ) -> Result<()> {
        let pinion_angle = y.q(super::state::idx::GAMMA_P);
        axpy(&mut self.tmp, y, 0.5 * dt, k1);
        train.derivative(t + 0.5 * dt, &self.tmp, &mut self.k2)?;
        axpy(&mut self.tmp, y, 0.5 * dt, &self.k2);
        train.derivative(t + 0.5 * dt, &self.tmp, &mut self.k3)?;
        axpy(&mut self.tmp, y, dt, &self.k3);
        train.derivative(t + dt, &self.tmp, &mut self.k4)?;
        let h6 = dt / 6.0;
        for i in 0..STATE_LEN {
            y.y[i] += h6 * (k1.y[i] + 2.0 * self.k2.y[i] + 2.0 * self.k3.y[i] + self.k4.y[i]);
        }
        if let Some((name, is_velocity)) = y.first_non_finite() {
            return Err(Error::NonFinite {
                quantity: if is_velocity {
                    format!("rate of {name}")
                } else {
                    name.to_string()
                },
                time_s: t + dt,
                pinion_angle_deg: pinion_angle.to_degrees(),
            });
        }
        Ok(())
    }
}

/// out = y + h·k
fn axpy(out: &mut State, y: &State, h: f64, k: &State) {
    for i in 0..STATE_LEN {
        out.y[i] = y.y[i] + h * k.y[i];
    }
}
