//! Static equilibrium of the gears on their elastic bearings (paper Fig. 6; the static
//! analysis): eqs 23–29 with zero accelerations and velocities, the gear loaded by M_brake and
//! the friction direction taken from the *kinematic* sliding direction
//! sign((z_p/z_g) h_g,f − h_p,f) (eq 21 with rigid-body speeds).
//!
//! At a fixed pinion angle Γ_p the unknowns are x = (g_g Γ_g, δ_p,x, δ_p,y, δ_g,x, δ_g,y) [m]
//! (only Γ_g with stiff bearings). The residual is eq 24 (gear moment minus M_brake, relative to
//! M_brake) and eqs 26–29 (tooth force minus bearing spring force, relative to M_brake/g_g). It is
//! solved by Newton's method with a central-difference Jacobian (the mesh model is a black box)
//! and a backtracking line search; the pinion's drive torque M_p follows from eq 23.
//!
//! [`static_mesh`] steps the pinion through one full tooth mesh of tooth pair 0 (entry to exit)
//! and reports, per position, each tooth force, the bearing forces, the transmission error and
//! the mesh stiffness.
//!
//! Sign conventions of the reported bearing forces: the force the bearing exerts on its gear,
//! −(c δ + d δ̇), resolved along the normal and frictional directions of eqs 39–40 in that gear's
//! bearing frame. The normal component is then positive (it pushes each gear toward the other)
//! and statically both gears carry the same pair (paper: "the bearing forces will also be the
//! same on both the pinion and the gear").

use crate::compliance::{LoadedContact, MeshForceModel};
use crate::contact::{distance_from_line_of_action, BearingDeflection, ContactKind};
use crate::dynamics::equations::contact_load;
use crate::dynamics::state::{idx, State};
use crate::dynamics::{BearingForce, BearingForces};
use crate::error::{Error, Result};
use crate::geometry::GearPair;
use crate::params::Params;
use nalgebra::{DMatrix, DVector};

/// Settings of the static analysis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StaticSettings {
    /// Hold the bearings rigid (only Γ_g unknown). Default false.
    pub stiff_bearings: bool,
    /// Newton stops when the largest relative residual is below this. Default 1e-10.
    pub tolerance: f64,
    /// A residual at which Newton may stop when no step decreases it any more (the noise floor
    /// of an iterative mesh force solve). Default 1e-8, far inside the 1e-6 moment balance
    /// the analysis must show.
    pub acceptable_residual: f64,
    /// Newton iteration limit. Default 60.
    pub max_iterations: usize,
    /// Central-difference step of the Jacobian [m] (on g_g Γ_g and the deflections). Default 1e-10 m.
    pub jacobian_step: f64,
    /// Number of pinion positions of [`static_mesh`] (entry to exit of one tooth pair).
    /// Default 241.
    pub positions: usize,
    /// Gap-closing step [m]: where no tooth is loaded (singular Jacobian) the gear is turned back
    /// by this arc of its base circle, which increases every overlap (δ = g_p Γ_p − g_g Γ_g + …).
    /// Default 1e-5 m (10 µm).
    pub gap_closing_step: f64,
    /// Smallest step fraction λ the backtracking line search tries before it gives up on a
    /// Newton step (λ = 1, ½, ¼, … ≥ this). Default 1e-4.
    pub line_search_min_step: f64,
    /// Factor by which the line search shrinks λ after a trial that does not decrease the
    /// largest residual (0 < factor < 1). Default 0.5.
    pub line_search_shrink: f64,
    /// Mesh stiffness [N/m] of the first guess without a neighbouring solution: the tooth
    /// overlap starts at (M_brake/g_g)/this. Default 3e8 N/m.
    pub start_mesh_stiffness: f64,
}

impl Default for StaticSettings {
    fn default() -> Self {
        Self {
            stiff_bearings: false,
            tolerance: 1e-10,
            acceptable_residual: 1e-8,
            max_iterations: 60,
            jacobian_step: 1e-10,
            positions: 241,
            gap_closing_step: 1e-5,
            line_search_min_step: 1e-4,
            line_search_shrink: 0.5,
            start_mesh_stiffness: 3e8,
        }
    }
}

impl StaticSettings {
    /// Checks the Newton settings; the error names the setting and its allowed range.
    pub fn validate(&self) -> Result<()> {
        for (field, value) in [
            ("jacobian_step", self.jacobian_step),
            ("gap_closing_step", self.gap_closing_step),
            ("start_mesh_stiffness", self.start_mesh_stiffness),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::out_of_range(field, value, "finite and > 0"));
            }
        }
        let lambda_min = self.line_search_min_step;
        if !(lambda_min > 0.0 && lambda_min <= 1.0) {
            return Err(Error::out_of_range(
                "line_search_min_step",
                lambda_min,
                "in (0, 1]",
            ));
        }
        let shrink = self.line_search_shrink;
        if !(shrink > 0.0 && shrink < 1.0) {
            return Err(Error::out_of_range(
                "line_search_shrink",
                shrink,
                "in (0, 1)",
            ));
        }
        Ok(())
    }
}

/// One contact of a static solution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StaticContact {
    pub loaded: LoadedContact,
    /// Signed friction force μ F sign(Δv_f,kinematic) [N] (along the pinion's frictional direction).
    pub friction_force: f64,
    /// Contact point, midway between the two surfaces' points, world frame [m].
    pub point: [f64; 2],
    /// Signed distance of that point from the theoretical line of action [m] (see
    /// [`distance_from_line_of_action`]).
    pub distance_from_line_of_action: f64,
}

/// The equilibrium at one pinion angle.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StaticSolution {
    /// Pinion rotation Γ_p [rad] (given) and gear rotation Γ_g [rad] (solved).
    pub pinion_angle: f64,
    pub gear_angle: f64,
    pub deflection: BearingDeflection,
    /// Drive torque M_p that holds the pinion (eq 23 with Γ̈_p = 0) [N m].
    pub pinion_torque: f64,
    pub contacts: Vec<StaticContact>,
    /// Bearing forces on pinion and gear, normal and frictional directions (eqs 39–40) [N].
    pub bearing_forces: BearingForces,
    /// Transmission error g_p Γ_p − g_g Γ_g [m].
    pub transmission_error: f64,
    /// Mesh stiffness: total tooth load over the largest overlap among loaded contacts [N/m]
    /// (0 when unloaded).
    pub mesh_stiffness: f64,
    /// Newton iterations used and the final largest relative residual.
    pub iterations: usize,
    pub residual: f64,
}

impl StaticSolution {
    /// Total normal tooth load Σ F_i [N].
    pub fn total_tooth_force(&self) -> f64 {
        self.contacts.iter().map(|c| c.loaded.force).sum()
    }

    /// The dynamic state of this equilibrium turning at the pinion speed `speed` [rad/s]:
    /// shafts twisted by M_p/c_1 and M_brake/c_2, every body at its rigid-body speed, bearings
    /// at rest.
    pub fn to_state(&self, params: &Params, speed: f64) -> State {
        let ratio = f64::from(params.pinion.teeth) / f64::from(params.gear.teeth);
        let mut y = State::default();
        let twist_1 = if params.drive.input_stiffness > 0.0 {
            self.pinion_torque / params.drive.input_stiffness
        } else {
            0.0
        };
        let twist_2 = if params.drive.output_stiffness > 0.0 {
            params.drive.brake_torque / params.drive.output_stiffness
        } else {
            0.0
        };
        y.set_q(idx::GAMMA_1, self.pinion_angle + twist_1);
        y.set_q(idx::GAMMA_P, self.pinion_angle);
        y.set_q(idx::GAMMA_G, self.gear_angle);
        y.set_q(idx::GAMMA_2, self.gear_angle - twist_2);
        y.set_q(idx::PINION_X, self.deflection.pinion_x);
        y.set_q(idx::PINION_Y, self.deflection.pinion_y);
        y.set_q(idx::GEAR_X, self.deflection.gear_x);
        y.set_q(idx::GEAR_Y, self.deflection.gear_y);
        y.set_v(idx::GAMMA_1, speed);
        y.set_v(idx::GAMMA_P, speed);
        y.set_v(idx::GAMMA_G, speed * ratio);
        y.set_v(idx::GAMMA_2, speed * ratio);
        y
    }
}

/// Kinematic friction sign at a contact for a pinion turning forward: sign of eq 21 with
/// Γ̇_g = Γ̇_p z_p/z_g and resting bearings.
pub fn kinematic_sliding_sign(params: &Params, lever_pinion: f64, lever_gear: f64) -> f64 {
    let ratio = f64::from(params.pinion.teeth) / f64::from(params.gear.teeth);
    let v = ratio * lever_gear - lever_pinion;
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Residuals of the static equations and their bookkeeping.
struct Problem<'a> {
    model: &'a dyn MeshForceModel,
    params: &'a Params,
    pair: GearPair,
    stiff: bool,
    pinion_angle: f64,
    buf: Vec<LoadedContact>,
}

impl Problem<'_> {
    fn unknowns(&self) -> usize {
        if self.stiff {
            1
        } else {
            5
        }
    }

    fn decode(&self, x: &DVector<f64>) -> (f64, BearingDeflection) {
        let gamma_g = x[0] / self.pair.gear.base_radius;
        let d = if self.stiff {
            BearingDeflection::default()
        } else {
            BearingDeflection {
                pinion_x: x[1],
                pinion_y: x[2],
                gear_x: x[3],
                gear_y: x[4],
            }
        };
        (gamma_g, d)
    }

    /// Residual r(x); also leaves the contacts in `self.buf`. Returns (r, pinion torque,
    /// tooth force sum in the bearing frames).
    fn residual(&mut self, x: &DVector<f64>) -> Result<(DVector<f64>, f64, [f64; 2])> {
        let (gamma_g, d) = self.decode(x);
        self.model
            .loaded_contacts(self.pinion_angle, gamma_g, &d, &mut self.buf)?;
        let mu = self.params.mesh.friction_coefficient;
        let (mut tp, mut tg, mut force) = (0.0, 0.0, [0.0; 2]);
        for lc in &self.buf {
            if !lc.force.is_finite() {
                return Err(Error::NonFinite {
                    quantity: "static tooth force".into(),
                    time_s: 0.0,
                    pinion_angle_deg: self.pinion_angle.to_degrees(),
                });
            }
            let c = &lc.contact;
            let sign = kinematic_sliding_sign(
                self.params,
                c.lever_arm_friction_pinion,
                c.lever_arm_friction_gear,
            );
            let load = contact_load(c, lc.force, mu * lc.force * sign);
            tp += load.torque_pinion;
            tg += load.torque_gear;
            force[0] += load.force[0];
            force[1] += load.force[1];
        }
        let m_brake = self.params.drive.brake_torque;
        let m_scale = m_brake.abs().max(1e-12);
        let f_scale = m_scale / self.pair.gear.base_radius;
        let mut r = DVector::zeros(self.unknowns());
        r[0] = (tg - m_brake) / m_scale;
        if !self.stiff {
            let (cp, cg) = (
                self.params.pinion.bearing_stiffness,
                self.params.gear.bearing_stiffness,
            );
            r[1] = (force[0] - cp * d.pinion_x) / f_scale;
            r[2] = (force[1] - cp * d.pinion_y) / f_scale;
            r[3] = (force[0] - cg * d.gear_x) / f_scale;
            r[4] = (force[1] - cg * d.gear_y) / f_scale;
        }
        Ok((r, tp, force))
    }
}

/// A first guess of the equilibrium from the rigid kinematics, the nominal tooth force
/// M_brake/g_g and the mesh stiffness `start_mesh_stiffness` [N/m].
fn initial_guess(
    pair: &GearPair,
    params: &Params,
    pinion_angle: f64,
    stiff: bool,
    start_mesh_stiffness: f64,
) -> DVector<f64> {
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let alpha0 = pair.working_pressure_angle;
    let f0 = params.drive.brake_torque / g_g;
    let (cp, cg) = (
        params.pinion.bearing_stiffness,
        params.gear.bearing_stiffness,
    );
    let overlap = f0 / start_mesh_stiffness;
    let mut x = DVector::zeros(if stiff { 1 } else { 5 });
    let mut approach = 0.0;
    if !stiff && cp > 0.0 && cg > 0.0 {
        let fb = [-f0 * alpha0.cos(), f0 * alpha0.sin()];
        x[1] = fb[0] / cp;
        x[2] = fb[1] / cp;
        x[3] = fb[0] / cg;
        x[4] = fb[1] / cg;
        approach = f0 * (1.0 / cp + 1.0 / cg);
    }
    x[0] = g_p * pinion_angle - approach - overlap;
    x
}

/// The neighbouring solution `g` moved to `pinion_angle`: the gear shifted by the rigid rotation
/// between the two positions, the bearing deflections kept.
fn warm_start(
    g: &StaticSolution,
    params: &Params,
    pair: &GearPair,
    pinion_angle: f64,
    n: usize,
) -> DVector<f64> {
    let mut x = DVector::zeros(n);
    let ratio = f64::from(params.pinion.teeth) / f64::from(params.gear.teeth);
    x[0] = pair.gear.base_radius * (g.gear_angle + ratio * (pinion_angle - g.pinion_angle));
    if n == 5 {
        x[1] = g.deflection.pinion_x;
        x[2] = g.deflection.pinion_y;
        x[3] = g.deflection.gear_x;
        x[4] = g.deflection.gear_y;
    }
    x
}

/// Checks the inputs of [`static_equilibrium`] before any work.
fn check_inputs(params: &Params, pinion_angle: f64, settings: &StaticSettings) -> Result<()> {
    if !pinion_angle.is_finite() {
        return Err(Error::out_of_range("pinion angle", pinion_angle, "finite"));
    }
    let elastic_ok = params.pinion.bearing_stiffness > 0.0 && params.gear.bearing_stiffness > 0.0;
    if !(settings.stiff_bearings || elastic_ok) {
        return Err(Error::out_of_range(
            "bearing_stiffness",
            format!(
                "{} / {}",
                params.pinion.bearing_stiffness, params.gear.bearing_stiffness
            ),
            "> 0 for elastic bearings (or use stiff bearings)",
        ));
    }
    settings.validate()
}

/// Solves the static equilibrium at pinion angle `pinion_angle` [rad], starting from `guess`
/// (a neighbouring solution) or from the rigid kinematics.
pub fn static_equilibrium(
    model: &dyn MeshForceModel,
    params: &Params,
    pinion_angle: f64,
    settings: &StaticSettings,
    guess: Option<&StaticSolution>,
) -> Result<StaticSolution> {
    check_inputs(params, pinion_angle, settings)?;
    let pair = GearPair::new(params);
    let mut problem = Problem {
        model,
        params,
        pair,
        stiff: settings.stiff_bearings,
        pinion_angle,
        buf: Vec::with_capacity(8),
    };
    let x0 = match guess {
        Some(g) => warm_start(g, params, &pair, pinion_angle, problem.unknowns()),
        None => initial_guess(
            &pair,
            params,
            pinion_angle,
            settings.stiff_bearings,
            settings.start_mesh_stiffness,
        ),
    };
    let (x, iterations, norm) = newton(&mut problem, x0, settings)?;
    solution(&mut problem, &x, iterations, norm)
}

/// Newton's method on the residual from `x`, with a central-difference Jacobian, the
/// gap-closing step where no tooth is loaded and a backtracking line search. Returns the
/// solution, the iterations used and the final largest relative residual.
fn newton(
    problem: &mut Problem<'_>,
    mut x: DVector<f64>,
    settings: &StaticSettings,
) -> Result<(DVector<f64>, usize, f64)> {
    let (mut r, _, _) = problem.residual(&x)?;
    let mut norm = r.amax();
    let mut iterations = 0;
    while norm > settings.tolerance {
        if iterations >= settings.max_iterations {
            if norm <= settings.acceptable_residual {
                break;
            }
            return Err(Error::NoConvergence {
                what: "the static force balance",
                iterations,
                residual: norm,
            });
        }
        iterations += 1;
        let jac = jacobian(problem, &x, settings.jacobian_step)?;
        let Some(step) = jac
            .lu()
            .solve(&(-&r))
            .filter(|s| s.iter().all(|v| v.is_finite()))
        else {
            // No loaded contact (singular Jacobian): turn the gear back to close the gap.
            let mut gap_step = DVector::zeros(x.len());
            gap_step[0] = settings.gap_closing_step * r[0].signum();
            x += gap_step;
            let (rt, _, _) = problem.residual(&x)?;
            r = rt;
            norm = r.amax();
            continue;
        };
        match line_search(problem, &x, &step, norm, settings)? {
            Some(t) => (x, r, norm) = (t.x, t.r, t.norm),
            // No descent left: the residual is at the noise floor of the mesh model.
            None if norm <= settings.acceptable_residual => break,
            None => {
                return Err(Error::NoConvergence {
                    what: "the static force balance (no step reduces its residual)",
                    iterations,
                    residual: norm,
                })
            }
        }
    }
    Ok((x, iterations, norm))
}

/// Central-difference Jacobian of the residual at `x` with step `h` [m].
fn jacobian(problem: &mut Problem<'_>, x: &DVector<f64>, h: f64) -> Result<DMatrix<f64>> {
    let n = problem.unknowns();
    let mut jac = DMatrix::zeros(n, n);
    for j in 0..n {
        let mut xp = x.clone();
        xp[j] += h;
        let (rp, _, _) = problem.residual(&xp)?;
        let mut xm = x.clone();
        xm[j] -= h;
        let (rm, _, _) = problem.residual(&xm)?;
        jac.set_column(j, &((rp - rm) / (2.0 * h)));
    }
    Ok(jac)
}

/// An accepted line-search trial: the point, its residual and that residual's largest entry.
struct Trial {
    x: DVector<f64>,
    r: DVector<f64>,
    norm: f64,
}

/// Backtracking line search on the largest residual: the first x + λ·step (λ = 1, shrinking by
/// `line_search_shrink` down to `line_search_min_step`) whose largest residual is below `norm`,
/// as a [`Trial`]; None if there is none.
fn line_search(
    problem: &mut Problem<'_>,
    x: &DVector<f64>,
    step: &DVector<f64>,
    norm: f64,
    settings: &StaticSettings,
) -> Result<Option<Trial>> {
    let mut lambda = 1.0;
    while lambda >= settings.line_search_min_step {
        let trial = x + lambda * step;
        let (rt, _, _) = problem.residual(&trial)?;
        let nt = rt.amax();
        if nt < norm {
            return Ok(Some(Trial {
                x: trial,
                r: rt,
                norm: nt,
            }));
        }
        lambda *= settings.line_search_shrink;
    }
    Ok(None)
}

/// The [`StaticSolution`] at the converged `x`: contacts with their friction forces, bearing
/// forces, transmission error and mesh stiffness.
fn solution(
    problem: &mut Problem<'_>,
    x: &DVector<f64>,
    iterations: usize,
    norm: f64,
) -> Result<StaticSolution> {
    let (params, pair, pinion_angle) = (problem.params, problem.pair, problem.pinion_angle);
    let (_, pinion_torque, force) = problem.residual(x)?;
    let (gamma_g, deflection) = problem.decode(x);
    let mu = params.mesh.friction_coefficient;
    let alpha0 = pair.working_pressure_angle;
    let contacts: Vec<StaticContact> = problem
        .buf
        .iter()
        .map(|lc| {
            let c = &lc.contact;
            let sign = kinematic_sliding_sign(
                params,
                c.lever_arm_friction_pinion,
                c.lever_arm_friction_gear,
            );
            let point = [
                0.5 * (c.point_pinion[0] + c.point_gear[0]),
                0.5 * (c.point_pinion[1] + c.point_gear[1]),
            ];
            StaticContact {
                loaded: *lc,
                friction_force: mu * lc.force * sign,
                point,
                distance_from_line_of_action: distance_from_line_of_action(&pair, point),
            }
        })
        .collect();
    // Statically the bearing carries the tooth force sum: c δ = Σ tooth force.
    let bearing = BearingForce::from_bearing_frame(force, alpha0);
    let total: f64 = contacts.iter().map(|c| c.loaded.force).sum();
    let max_overlap = contacts
        .iter()
        .filter(|c| c.loaded.force > 0.0)
        .map(|c| c.loaded.contact.overlap)
        .fold(0.0_f64, f64::max);
    Ok(StaticSolution {
        pinion_angle,
        gear_angle: gamma_g,
        deflection,
        pinion_torque,
        contacts,
        bearing_forces: BearingForces {
            pinion: bearing,
            gear: bearing,
        },
        transmission_error: pair.pinion.base_radius * pinion_angle
            - pair.gear.base_radius * gamma_g,
        mesh_stiffness: if max_overlap > 0.0 {
            total / max_overlap
        } else {
            0.0
        },
        iterations,
        residual: norm,
    })
}

/// Pinion angles [rad] bounding one full mesh of tooth pair 0: from a fifth of a base pitch
/// before the theoretical start of contact (sharp tips) to a fifth after its end, so that the
/// extended contact of the loaded teeth outside the line of action is included.
pub fn mesh_angle_range(pair: &GearPair) -> (f64, f64) {
    let (g_p, g_g) = (pair.pinion.base_radius, pair.gear.base_radius);
    let alpha0 = pair.working_pressure_angle;
    let rho_tip_p = (pair.pinion.tip_radius.powi(2) - g_p * g_p).sqrt();
    let rho_tip_g = (pair.gear.tip_radius.powi(2) - g_g * g_g).sqrt();
    let line = pair.center_distance * alpha0.sin();
    let rho_pitch = g_p * alpha0.tan();
    let start = line - rho_tip_g; // pinion roll length where contact starts
    let margin = 0.2 * pair.base_pitch();
    (
        (start - margin - rho_pitch) / g_p,
        (rho_tip_p + margin - rho_pitch) / g_p,
    )
}

/// The static analysis through one tooth mesh: `settings.positions` equally spaced pinion
/// angles over [`mesh_angle_range`], each solved by [`static_equilibrium`] warm-started from its
/// neighbour.
pub fn static_mesh(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &StaticSettings,
) -> Result<Vec<StaticSolution>> {
    if settings.positions < 2 {
        return Err(Error::out_of_range("positions", settings.positions, "≥ 2"));
    }
    let pair = GearPair::new(params);
    let (from, to) = mesh_angle_range(&pair);
    let mut rows: Vec<StaticSolution> = Vec::with_capacity(settings.positions);
    for i in 0..settings.positions {
        let angle = from + (to - from) * i as f64 / (settings.positions - 1) as f64;
        let sol = solve_position(model, params, angle, settings, rows.last())?;
        rows.push(sol);
    }
    Ok(rows)
}

/// Sub-steps of the continuation of [`solve_position`].
const CONTINUATION_STEPS: usize = 8;

/// One position of a sweep over pinion angles: [`static_equilibrium`] warm-started from the
/// previous position's solution. Where Newton does not converge from there (a contact that
/// appears between the two positions can leave the warm start outside Newton's basin), it is
/// retried from the cold start, then by continuation: [`CONTINUATION_STEPS`] equal steps of the
/// pinion angle from the previous position, each warm-started from the last. The first of these
/// that converges is the solution (each is held to the same tolerance); when none does, the
/// warm start's error, saying where. A position that converges at once is unchanged.
fn solve_position(
    model: &dyn MeshForceModel,
    params: &Params,
    angle: f64,
    settings: &StaticSettings,
    previous: Option<&StaticSolution>,
) -> Result<StaticSolution> {
    let first = match static_equilibrium(model, params, angle, settings, previous) {
        Err(e @ Error::NoConvergence { .. }) => e,
        done => return done.map_err(|e| e.at_position(angle)),
    };
    let Some(previous) = previous else {
        return Err(first.at_position(angle));
    };
    if let Ok(sol) = static_equilibrium(model, params, angle, settings, None) {
        return Ok(sol);
    }
    let mut last = previous.clone();
    for k in 1..=CONTINUATION_STEPS {
        let a = if k == CONTINUATION_STEPS {
            angle
        } else {
            previous.pinion_angle
                + (angle - previous.pinion_angle) * k as f64 / CONTINUATION_STEPS as f64
        };
        match static_equilibrium(model, params, a, settings, Some(&last)) {
            Ok(sol) => last = sol,
            Err(_) => return Err(first.at_position(angle)),
        }
    }
    Ok(last)
}

/// Pinion angles [rad] of `revolutions` pinion revolutions, from the start of
/// [`mesh_angle_range`] (teeth that differ — pitch deviations, eccentricity — repeat only once
/// per revolution).
pub fn revolutions_angle_range(pair: &GearPair, revolutions: f64) -> (f64, f64) {
    let (from, _) = mesh_angle_range(pair);
    (from, from + revolutions * std::f64::consts::TAU)
}

/// The static analysis over `revolutions` pinion revolutions: `settings.positions` equally
/// spaced pinion angles over [`revolutions_angle_range`], each warm-started from its neighbour.
pub fn static_revolutions(
    model: &dyn MeshForceModel,
    params: &Params,
    settings: &StaticSettings,
    revolutions: f64,
) -> Result<Vec<StaticSolution>> {
    if settings.positions < 2 {
        return Err(Error::out_of_range("positions", settings.positions, "≥ 2"));
    }
    if !(revolutions.is_finite() && revolutions > 0.0) {
        return Err(Error::out_of_range("revolutions", revolutions, "> 0"));
    }
    let pair = GearPair::new(params);
    let (from, to) = revolutions_angle_range(&pair, revolutions);
    let mut rows: Vec<StaticSolution> = Vec::with_capacity(settings.positions);
    for i in 0..settings.positions {
        let angle = from + (to - from) * i as f64 / (settings.positions - 1) as f64;
        let sol = solve_position(model, params, angle, settings, rows.last())?;
        rows.push(sol);
    }
    Ok(rows)
}

/// The kind of the contact as the JSON/CSV name.
pub fn contact_kind_name(kind: ContactKind) -> &'static str {
    kind.name()
}
