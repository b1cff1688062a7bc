//! The longest stable step of the explicit Runge–Kutta integrator for a parameter set.
//!
//! Classical RK4 is stable for λΔt inside its stability region, which holds the half-disc
//! |λΔt| ≤ 2.6 of the left half-plane (it reaches 2.79 on the negative real axis and 2.83 on
//! the imaginary one). Each spring–damper of eqs 23–29 with stiffness k, damping d and
//! effective mass m has eigenvalues of magnitude |λ| ≤ √(k/m) + d/m, so the step
//! Δt ≤ [`RK4_STABILITY_RADIUS`] / max |λ| is stable for all of them. The mesh spring is taken
//! at twice ISO 6336-1's c_γα·b (scaled by E / 206 GPa), above the real mesh stiffness of any
//! gear pair the compliance model meets.

use crate::compliance::stiffness::iso6336_stiffness;
use crate::geometry::GearPair;
use crate::params::Params;

/// |λΔt| allowed: inside RK4's stability region with a margin (its half-disc is 2.6).
pub const RK4_STABILITY_RADIUS: f64 = 2.0;

/// The stable step and the spring–damper that limits it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StableStep {
    /// The longest stable time step [s].
    pub dt: f64,
    /// The bound on the largest eigenvalue magnitude |λ| [1/s].
    pub rate: f64,
    /// The config key of the stiffness or damping that dominates `rate`.
    pub limiting_key: &'static str,
}

/// One spring–damper: √(k/m) + d/m [1/s], with the key of its larger term.
fn rate(
    k: f64,
    d: f64,
    inverse_mass: f64,
    k_key: &'static str,
    d_key: &'static str,
) -> (f64, &'static str) {
    let (omega, decay) = ((k * inverse_mass).sqrt(), d * inverse_mass);
    (omega + decay, if omega >= decay { k_key } else { d_key })
}

/// The longest stable RK4 step for `params` (bearings held rigid when `stiff_bearings`).
pub fn stable_time_step(params: &Params, stiff_bearings: bool) -> StableStep {
    let pair = GearPair::new(params);
    let (p, g, drive) = (&params.pinion, &params.gear, &params.drive);
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let (_, c_ga) = iso6336_stiffness(&pair, params.geometry.rack.dedendum_factor);
    // c_γα [N/(mm µm)] × b [mm] → N/µm → N/m, for steel (E = 206 GPa) scaled to the material.
    let mesh_stiffness =
        2.0 * c_ga * params.geometry.face_width * 1e9 * (params.material.youngs_modulus / 206e9);
    let translation = if stiff_bearings {
        0.0
    } else {
        1.0 / p.mass + 1.0 / g.mass
    };
    let mesh_inverse_mass = g_p * g_p / p.inertia + g_g * g_g / g.inertia + translation;
    let mut springs = vec![
        rate(
            mesh_stiffness,
            params.mesh.damping,
            mesh_inverse_mass,
            "geometry.face_width_mm",
            "mesh.damping_n_s_per_m",
        ),
        rate(
            drive.input_stiffness,
            drive.input_damping,
            1.0 / drive.input_inertia + 1.0 / p.inertia,
            "drive.input_stiffness_n_m_per_rad",
            "drive.input_damping_n_m_s_per_rad",
        ),
        rate(
            drive.output_stiffness,
            drive.output_damping,
            1.0 / drive.output_inertia + 1.0 / g.inertia,
            "drive.output_stiffness_n_m_per_rad",
            "drive.output_damping_n_m_s_per_rad",
        ),
    ];
    if !stiff_bearings {
        springs.push(rate(
            p.bearing_stiffness,
            p.bearing_damping,
            1.0 / p.mass,
            "pinion.bearing_stiffness_n_per_m",
            "pinion.bearing_damping_n_s_per_m",
        ));
        springs.push(rate(
            g.bearing_stiffness,
            g.bearing_damping,
            1.0 / g.mass,
            "gear.bearing_stiffness_n_per_m",
            "gear.bearing_damping_n_s_per_m",
        ));
    }
    let (rate, limiting_key) = springs
        .into_iter()
        .fold((0.0, "geometry.face_width_mm"), |a, b| {
            if b.0 > a.0 {
                b
            } else {
                a
            }
        });
    StableStep {
        dt: RK4_STABILITY_RADIUS / rate,
        rate,
        limiting_key,
    }
}

/// The stable step of `params`, or the refusal of a parameter set whose stable step is shorter
/// than the shortest time step allowed ([`crate::config::limits::MAX_TIME_STEP_S`]), naming
/// the stiffness or damping that limits it.
pub fn check_integrable(params: &Params, stiff_bearings: bool) -> crate::Result<StableStep> {
    let stable = stable_time_step(params, stiff_bearings);
    let shortest = crate::config::limits::MAX_TIME_STEP_S.min;
    if stable.dt.is_nan() || stable.dt < shortest {
        let shown = crate::config::parameter_table::PARAMETERS
            .iter()
            .find(|s| s.key == stable.limiting_key)
            .map_or_else(String::new, |s| s.format_shown(s.shown(params)));
        return Err(crate::Error::out_of_range(
            stable.limiting_key,
            shown,
            format!(
                "a value that keeps the equations of motion integrable: with this one the \
                 explicit Runge–Kutta step would have to be {:.2e} s (|λ| = {:.2e} 1/s), below \
                 the shortest allowed, {shortest:e} s",
                stable.dt, stable.rate
            ),
        ));
    }
    Ok(stable)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RK4's amplification factor R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 for the test equation
    /// y′ = λy, z = λΔt (complex, as (re, im)).
    fn amplification(re: f64, im: f64) -> f64 {
        let (mut term, mut sum) = ((1.0, 0.0), (1.0, 0.0));
        for k in 1..=4 {
            // term ← term · z / k
            term = (
                (term.0 * re - term.1 * im) / f64::from(k),
                (term.0 * im + term.1 * re) / f64::from(k),
            );
            sum = (sum.0 + term.0, sum.1 + term.1);
        }
        sum.0.hypot(sum.1)
    }

    #[test]
    fn rk4_is_stable_on_the_whole_left_half_disc_of_the_chosen_radius() {
        // Every z with |z| ≤ RK4_STABILITY_RADIUS and Re z ≤ 0: |R(z)| ≤ 1 (sampled finely).
        for i in 0..=400 {
            let angle = std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * f64::from(i) / 400.0;
            for j in 1..=100 {
                let r = RK4_STABILITY_RADIUS * f64::from(j) / 100.0;
                let a = amplification(r * angle.cos(), r * angle.sin());
                assert!(a <= 1.0 + 1e-12, "|R| = {a} at |z| = {r}, arg {angle}");
            }
        }
        // And the radius is not needlessly small: on the negative real axis RK4 stays stable
        // up to 2.785.
        assert!(amplification(-2.78, 0.0) <= 1.0 && amplification(-2.80, 0.0) > 1.0);
    }

    #[test]
    fn the_papers_step_is_well_inside_the_stable_step_and_a_stiff_bearing_limits_it() {
        let paper = Params::default();
        let s = stable_time_step(&paper, false);
        // The default 5 µs step has a margin of more than 5 for the paper's set.
        assert!(s.dt > 5.0 * 5e-6, "{s:?}");
        let mut stiff = paper;
        stiff.pinion.bearing_stiffness = 1e13;
        let s = stable_time_step(&stiff, false);
        assert_eq!(s.limiting_key, "pinion.bearing_stiffness_n_per_m");
        // √(k/m) + d/m with m = 1.53 kg: 2.56e6 + 915 1/s.
        let expected =
            (1e13 / paper.pinion.mass).sqrt() + paper.pinion.bearing_damping / paper.pinion.mass;
        assert!((s.rate - expected).abs() < 1e-9 * expected, "{s:?}");
        // Rigid bearings take the bearing springs out.
        assert_ne!(
            stable_time_step(&stiff, true).limiting_key,
            "pinion.bearing_stiffness_n_per_m"
        );
    }
}
