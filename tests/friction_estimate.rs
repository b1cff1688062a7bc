//! Fourier analysis and forced response of the frictional-direction estimate (eqs 44–47).
//!
//! The Fourier code is checked on signals with closed-form coefficients; the steady response of
//! the damped oscillator (the derived eq 46) is checked by its ODE residual and against a direct
//! Runge–Kutta integration that has run long past the transient.

use gearscope::analysis::friction_estimate::{
    fourier_coefficients, friction_estimate, FourierSeries, FrictionEstimateSettings, Oscillator,
};
use gearscope::Params;
use std::f64::consts::PI;

fn grid(n: usize, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            (t, f(t))
        })
        .collect()
}

#[test]
fn fourier_coefficients_of_a_square_wave_are_four_over_pi_j_for_odd_j() {
    // Square wave +1 on (0, π), −1 on (π, 2π), the jump given by two samples at θ = π:
    // b_j = 4/(π j) for odd j, 0 for even j, a_j = 0, mean 0. The piecewise-linear integration
    // is exact for a piecewise-constant signal, so only round-off remains (1e-12).
    let s = vec![(0.0, 1.0), (PI, 1.0), (PI, -1.0), (2.0 * PI, -1.0)];
    let f = fourier_coefficients(&s, 9).unwrap();
    assert!(f.mean.abs() < 1e-12);
    for k in 0..9 {
        let j = (k + 1) as f64;
        let b = if (k + 1) % 2 == 1 {
            4.0 / (PI * j)
        } else {
            0.0
        };
        assert!(
            (f.sin[k] - b).abs() < 1e-12,
            "b_{}: {} vs {b}",
            k + 1,
            f.sin[k]
        );
        assert!(f.cos[k].abs() < 1e-12, "a_{}: {}", k + 1, f.cos[k]);
    }
}

#[test]
fn fourier_coefficients_of_a_triangle_wave_match_the_closed_form() {
    // Triangle |θ − π| on [0, 2π] is piecewise linear (exact for the method):
    // mean π/2, a_j = 4/(π j²) for odd j, b_j = 0.
    let s = vec![(0.0, PI), (PI, 0.0), (2.0 * PI, PI)];
    let f = fourier_coefficients(&s, 7).unwrap();
    assert!((f.mean - PI / 2.0).abs() < 1e-12);
    for k in 0..7 {
        let j = (k + 1) as f64;
        let a = if (k + 1) % 2 == 1 {
            4.0 / (PI * j * j)
        } else {
            0.0
        };
        assert!((f.cos[k] - a).abs() < 1e-12 && f.sin[k].abs() < 1e-12);
    }
}

#[test]
fn fourier_coefficients_of_a_smooth_signal_converge_with_the_sample_count() {
    // f = 3 + 2 cos θ − 5 sin 3θ sampled on n points: the linear interpolant's error is
    // O(h²) ≈ (2π/n)²/12 × |f''| ≲ 45 (2π/n)²/12 → 1e-4 for n = 4096.
    let s = grid(4096, |t| 3.0 + 2.0 * t.cos() - 5.0 * (3.0 * t).sin());
    let f = fourier_coefficients(&s, 5).unwrap();
    let tol = 1e-4;
    assert!((f.mean - 3.0).abs() < tol);
    assert!((f.cos[0] - 2.0).abs() < tol && (f.sin[2] + 5.0).abs() < tol);
    assert!(f.sin[0].abs() < tol && f.cos[2].abs() < tol && f.cos[1].abs() < tol);
}

#[test]
fn fourier_samples_must_span_exactly_one_period() {
    let s = vec![(0.0, 1.0), (PI, 1.0)];
    assert!(fourier_coefficients(&s, 3).is_err());
    let s = vec![(0.0, 1.0), (2.0 * PI, f64::NAN)];
    assert!(fourier_coefficients(&s, 3).is_err());
}

fn paper_pinion_oscillator() -> Oscillator {
    let p = Params::default();
    Oscillator {
        mass: p.pinion.mass,
        damping: p.pinion.bearing_damping,
        stiffness: p.pinion.bearing_stiffness,
    }
}

fn test_forcing() -> FourierSeries {
    FourierSeries {
        mean: 100.0,
        cos: vec![300.0, -50.0, 20.0, 0.0, 10.0],
        sin: vec![1000.0, 400.0, -250.0, 120.0, -80.0],
    }
}

#[test]
fn steady_response_satisfies_the_oscillator_equation() {
    // Residual m ẍ + d ẋ + c x − f(t) with ẍ by central differences of the analytic ẋ
    // (step 1e-8 s: truncation ~ (ω h)² ≈ 1e-7 relative at the highest harmonic).
    let osc = paper_pinion_oscillator();
    let f = test_forcing();
    let omega = osc.natural_frequency() / 2.0;
    let h = 1e-8;
    for k in 0..50 {
        let t = 1.3e-4 * k as f64;
        let (x, v) = osc.steady_response(&f, omega, t);
        let (_, vp) = osc.steady_response(&f, omega, t + h);
        let (_, vm) = osc.steady_response(&f, omega, t - h);
        let a = (vp - vm) / (2.0 * h);
        let res = osc.mass * a + osc.damping * v + osc.stiffness * x - f.eval(omega * t);
        // Scale: the forcing amplitude (~1.5 kN); the resonant terms are ~12× that.
        assert!(res.abs() < 1e-4 * 1500.0, "t = {t}: residual {res}");
    }
}

#[test]
fn steady_response_matches_a_long_runge_kutta_integration() {
    // Integrate m ẍ + d ẋ + c x = f(t) with RK4 from rest for 60 decay times 1/(ζ ω_n)
    // (ζ = 0.04: transient e^{-60} ≈ 1e-26 of its start), then compare with the steady formula.
    // RK4 with 400 steps per period of the fastest harmonic: error ~ (ω dt)^4 ≈ 1e-8 relative.
    let osc = paper_pinion_oscillator();
    let f = test_forcing();
    let omega = osc.natural_frequency() / 3.0;
    let zeta = osc.damping / (2.0 * (osc.stiffness * osc.mass).sqrt());
    let t_end = 60.0 / (zeta * osc.natural_frequency());
    let w_max = 5.0 * omega;
    let dt = 2.0 * PI / w_max / 400.0;
    let steps = (t_end / dt).ceil() as usize;
    let rhs = |t: f64, x: f64, v: f64| -> (f64, f64) {
        (
            v,
            (f.eval(omega * t) - osc.damping * v - osc.stiffness * x) / osc.mass,
        )
    };
    let (mut t, mut x, mut v) = (0.0, 0.0, 0.0);
    for _ in 0..steps {
        let (k1x, k1v) = rhs(t, x, v);
        let (k2x, k2v) = rhs(t + dt / 2.0, x + dt / 2.0 * k1x, v + dt / 2.0 * k1v);
        let (k3x, k3v) = rhs(t + dt / 2.0, x + dt / 2.0 * k2x, v + dt / 2.0 * k2v);
        let (k4x, k4v) = rhs(t + dt, x + dt * k3x, v + dt * k3v);
        x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        t += dt;
    }
    let (xs, vs) = osc.steady_response(&f, omega, t);
    let amp = osc.peak_to_peak_displacement(&f, omega, 4096);
    assert!((x - xs).abs() < 1e-6 * amp, "x {x} vs {xs} (pp {amp})");
    assert!((v - vs).abs() < 1e-6 * amp * w_max, "v {v} vs {vs}");
}

#[test]
fn a_single_resonant_sine_gives_the_closed_form_peak_to_peak() {
    // Forcing b sin(ω_n t) at resonance: |x| = b / (d ω_n), so ΔF = c · 2 b / (d ω_n).
    let osc = paper_pinion_oscillator();
    let wn = osc.natural_frequency();
    let f = FourierSeries {
        mean: 0.0,
        cos: vec![0.0],
        sin: vec![100.0],
    };
    let pp = osc.peak_to_peak_displacement(&f, wn, 8192);
    let exact = 2.0 * 100.0 / (osc.damping * wn);
    // Sampling the extreme of one sinusoid on 8192 points: low by ≤ (π/8192)²/2 = 7e-8.
    assert!(((pp - exact) / exact).abs() < 1e-7, "{pp} vs {exact}");
}

#[test]
fn estimate_of_a_pitch_point_reversal_peaks_at_the_critical_speeds() {
    // A square-wave friction force ±500 N reversing at mid-period (the pitch point) is odd and
    // has only odd harmonics 4·500/(π j): at ω_p,f / 2 the resonant harmonic j = 2 is absent and
    // the response is much smaller than at ω_p,f / 1 and ω_p,f / 3.
    let s = vec![(0.0, 500.0), (PI, 500.0), (PI, -500.0), (2.0 * PI, -500.0)];
    let params = Params::default();
    let e = friction_estimate(&s, &params, &FrictionEstimateSettings::default()).unwrap();
    let osc = paper_pinion_oscillator();
    // i = 1: dominated by the resonant j = 1 term, amplitude b_1 c/(d ω_n) on each side.
    let b1 = 4.0 * 500.0 / PI;
    let resonant = 2.0 * b1 * osc.stiffness / (osc.damping * osc.natural_frequency());
    assert!(
        ((e.delta_f_pinion[0] - resonant) / resonant).abs() < 0.1,
        "{} vs resonant term {resonant}",
        e.delta_f_pinion[0]
    );
    assert!(e.delta_f_pinion[1] < 0.2 * e.delta_f_pinion[0]);
    assert!(e.delta_f_pinion[2] > 2.0 * e.delta_f_pinion[1]);
    // A purely odd signal: sine-only and full series agree (a_j = 0 to round-off).
    for k in 0..4 {
        assert!(
            (e.delta_f_pinion[k] - e.delta_f_pinion_sine_only[k]).abs()
                < 1e-6 * e.delta_f_pinion[k]
        );
    }
}

#[test]
fn one_mesh_period_cut_from_a_longer_record_gives_the_same_coefficients() {
    // A signal periodic in the pinion angle with period 2π/z_p, sampled over 1.56 periods (the
    // span of a static mesh analysis) from an arbitrary start: cutting any one period and
    // shifting the phase origin by z_p ΔΓ turns (a_j, b_j) by the angle j z_p ΔΓ; the amplitude
    // √(a_j² + b_j²) stays 2.0 for j = 1 and 0.7 for j = 3. Linear interpolation on 3000 samples
    // per period: error ~ h²|f''|/12 ≈ 1e-5.
    use gearscope::analysis::friction_estimate::one_mesh_period;
    let zp = 20u32;
    let pitch = 2.0 * PI / f64::from(zp);
    let f = |g: f64| {
        let th = f64::from(zp) * g;
        0.5 + 2.0 * (th + 0.3).sin() + 0.7 * (3.0 * th - 1.0).cos()
    };
    let n = 4680;
    let g0 = -0.8 * pitch;
    let samples: Vec<(f64, f64)> = (0..=n)
        .map(|k| {
            let g = g0 + 1.56 * pitch * k as f64 / n as f64;
            (g, f(g))
        })
        .collect();
    for start in [-0.8 * pitch, -0.5 * pitch, -0.2468 * pitch] {
        let period = one_mesh_period(&samples, zp, start).unwrap();
        let c = fourier_coefficients(&period, 4).unwrap();
        let amp = |k: usize| c.cos[k].hypot(c.sin[k]);
        assert!((c.mean - 0.5).abs() < 1e-4);
        assert!((amp(0) - 2.0).abs() < 1e-4 && (amp(2) - 0.7).abs() < 1e-4);
        assert!(amp(1) < 1e-4 && amp(3) < 1e-4);
    }
    assert!(one_mesh_period(&samples, zp, 0.0).is_err());
}

#[test]
fn static_frictional_force_reverses_at_the_pitch_point_with_the_tooth_friction() {
    // With the linear involute mesh (equal pair stiffness, involute contact only) the static
    // frictional bearing force is ±μ F in the single-contact zone around the pitch point and
    // μ (F_1 − F_2) in the double-contact zone; the reversal lies at the pitch point Γ_p = 0,
    // where the kinematic sliding velocity changes sign. The bisection localises it to
    // 2⁻³⁰ of a 0.05° step. Under load the pitch point moves off Γ_p = 0 by at most the sum of
    // the deflections along the line of action over the base radius,
    // (F/c_p + F/c_g + F/k)/g_p with F = M_brake/g_g (≈ 6e-3 rad here).
    use gearscope::analysis::friction_estimate::static_frictional_force;
    use gearscope::analysis::static_mesh::{static_equilibrium, StaticSettings};
    use gearscope::dynamics::reference_models::{ContactLimits, InvoluteLinearMesh};
    let params = Params::default();
    let model = InvoluteLinearMesh::new(&params, 1.9e8, ContactLimits::SharpTips);
    let s = static_frictional_force(
        &model,
        &params,
        &StaticSettings::default(),
        &FrictionEstimateSettings::default(),
    )
    .unwrap();
    assert_eq!(s.first().unwrap().0, -PI);
    assert_eq!(s.last().unwrap().0, PI);
    // The largest jump between neighbouring samples, in phase θ = z_p Γ_p.
    let (k, _) = s
        .windows(2)
        .enumerate()
        .map(|(k, w)| (k, (w[1].1 - w[0].1).abs()))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let zp = f64::from(params.pinion.teeth);
    let jump_angle = s[k].0 / zp;
    let g = gearscope::geometry::basic::GearPair::new(&params)
        .pinion
        .base_radius;
    let f_nominal = params.drive.brake_torque / g;
    let bound = f_nominal
        * (1.0 / params.pinion.bearing_stiffness
            + 1.0 / params.gear.bearing_stiffness
            + 1.0 / 1.9e8)
        / g;
    assert!(
        jump_angle.abs() < bound,
        "jump at Γ_p = {jump_angle}, bound {bound}"
    );
    // Sharp compared with the 2π/360 step: within 1e-4 of it (the bisection may stop earlier
    // than 2⁻³⁰ where Newton cannot converge on the discontinuous residual next to the jump).
    let step = 2.0 * PI / 360.0;
    assert!(
        s[k + 1].0 - s[k].0 < 1e-4 * step,
        "jump not localised: {}",
        s[k + 1].0 - s[k].0
    );
    // Either side of the jump, 0.01 rad away (inside the single-contact zone, half-width
    // (2 − ε) π/z_p ≈ 0.07 rad): one loaded contact, friction force μ F with the sign of that
    // side of the jump. The bearing deflections tilt the line of action against α_0 by at most
    // (F/c_p + F/c_g)/a_0, which adds F times that angle to the frictional component.
    let mu = params.mesh.friction_coefficient;
    for (angle, sample) in [(jump_angle - 0.01, s[k].1), (jump_angle + 0.01, s[k + 1].1)] {
        let sol =
            static_equilibrium(&model, &params, angle, &StaticSettings::default(), None).unwrap();
        let loaded: Vec<f64> = sol
            .contacts
            .iter()
            .map(|c| c.loaded.force)
            .filter(|f| *f > 0.0)
            .collect();
        assert_eq!(loaded.len(), 1);
        let f = sol.bearing_forces.pinion.frictional;
        assert!(f.signum() == sample.signum(), "{f} vs sample {sample}");
        let tilt = loaded[0]
            * (1.0 / params.pinion.bearing_stiffness + 1.0 / params.gear.bearing_stiffness)
            / gearscope::geometry::basic::GearPair::new(&params).center_distance;
        assert!(
            (f.abs() - mu * loaded[0]).abs() < loaded[0] * tilt,
            "{f} vs μF = {}",
            mu * loaded[0]
        );
    }
}
