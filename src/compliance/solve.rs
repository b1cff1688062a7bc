//! The contact forces of eqs 30–31: for k simultaneous contacts with overlaps δ_i,
//!
//! u_p,c,i(F_i) + u_g,c,i(F_i) + Σ_j (α_p,i,j + α_g,i,j) F_j = δ_i  for every loaded contact,
//! F_i ≥ 0, and for an unloaded one (F_i = 0) the gap Σ_j α_ij F_j − δ_i ≥ 0.
//!
//! This is a monotone nonlinear complementarity problem (u_c increasing, α symmetric positive
//! definite), with a unique solution. It is solved by Newton's method on an active set: Newton
//! on the loaded contacts (u_c extended oddly through F = 0), then the contact with the most
//! negative force leaves the set or the most penetrating unloaded one joins it, until neither
//! happens. Everything lives on the stack: no allocation.

use super::hertz::{compression_with_curvature, HertzMaterial};
use crate::error::FeError;
use crate::{Error, Result};

/// The most contacts one solve handles.
pub const MAX_CONTACTS: usize = 8;

/// The near-contact law u_p,c(F) + u_g,c(F) of one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearContactLaw {
    /// Effective radius R, 1/R = 1/ρ_p + 1/ρ_g [m].
    pub radius: f64,
    /// Evaluation depths h of the pinion's and the gear's tables [m].
    pub depth_pinion: f64,
    pub depth_gear: f64,
    /// Face width L [m].
    pub face_width: f64,
    pub material: HertzMaterial,
}

impl NearContactLaw {
    /// u_p,c(F) + u_g,c(F) [m] and its derivative [m/N].
    #[inline]
    pub fn eval(&self, force: f64) -> (f64, f64) {
        let (u, du, _) = self.eval_with_curvature(force);
        (u, du)
    }

    /// u_p,c(F) + u_g,c(F) [m], its derivative [m/N] and its second derivative [m/N²].
    #[inline]
    pub fn eval_with_curvature(&self, force: f64) -> (f64, f64, f64) {
        let p = compression_with_curvature(
            force,
            self.depth_pinion,
            self.radius,
            &self.material,
            self.face_width,
        );
        // Both bodies are read at the same depth by default: the second term is the first (the
        // same arithmetic, so the same bits), and its cost is saved (≈ 11 % of a step).
        if self.depth_gear == self.depth_pinion {
            return (p.u + p.u, p.du + p.du, p.d2u + p.d2u);
        }
        let g = compression_with_curvature(
            force,
            self.depth_gear,
            self.radius,
            &self.material,
            self.face_width,
        );
        (p.u + g.u, p.du + g.du, p.d2u + g.d2u)
    }
}

/// Tolerances of the force solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSolveSettings {
    /// Tolerance ε on the residual G of eq 30 relative to the largest overlap (default 1e-9):
    /// Newton stops at max|G_i| ≤ ε max δ_i. The force error is J⁻¹G with J = α + diag(u_c′),
    /// and ‖J⁻¹‖₂ ≤ 1/λ_min(α) (α symmetric positive definite, u_c′ ≥ 0), so the relative
    /// force error is at most about ε √k cond(α).
    pub relative_tolerance: f64,
    /// Newton iterations per active set (default 60).
    pub max_newton_iterations: usize,
}

impl Default for ForceSolveSettings {
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-9,
            max_newton_iterations: 60,
        }
    }
}

/// Solves eqs 30–31. `overlap[i]` = δ_i [m], `flexibility[i][j]` = α_p,i,j + α_g,i,j [m/N] for
/// i, j < k = overlap.len(), `laws[i]` the near-contact law of contact i. Writes F_i ≥ 0 [N]
/// into `forces[..k]`.
pub fn solve_contact_forces(
    overlap: &[f64],
    flexibility: &[[f64; MAX_CONTACTS]; MAX_CONTACTS],
    laws: &[NearContactLaw],
    settings: &ForceSolveSettings,
    forces: &mut [f64],
) -> Result<()> {
    let none = [0.0; MAX_CONTACTS];
    let start = &none[..overlap.len().min(MAX_CONTACTS)];
    solve_contact_forces_from(overlap, flexibility, laws, settings, start, forces)
}

/// [`solve_contact_forces`] with Newton started at `start[i]` [N] when every penetrating
/// contact has a start > 0 (the forces of a nearby earlier solve, e.g. the previous stage of
/// a time step), else from the secant start. The solution is unique, so the start only
/// changes how many iterations reach the tolerance.
pub fn solve_contact_forces_from(
    overlap: &[f64],
    flexibility: &[[f64; MAX_CONTACTS]; MAX_CONTACTS],
    laws: &[NearContactLaw],
    settings: &ForceSolveSettings,
    start: &[f64],
    forces: &mut [f64],
) -> Result<()> {
    let mut starts = [ContactLawPoint::default(); MAX_CONTACTS];
    for (s, &f) in starts.iter_mut().zip(start) {
        s.force = f;
    }
    let mut solved = [ContactLawPoint::default(); MAX_CONTACTS];
    let (ns, nf) = (
        start.len().min(MAX_CONTACTS),
        forces.len().min(MAX_CONTACTS),
    );
    solve_contact_forces_predicted(
        overlap,
        flexibility,
        laws,
        settings,
        &starts[..ns],
        &mut solved[..nf],
    )?;
    for (f, s) in forces.iter_mut().zip(&solved[..nf]) {
        *f = s.force;
    }
    Ok(())
}

/// A force with the near-contact law's value u_c(F) [m] and slope u_c′(F) [m/N] there (both 0
/// where unknown or F = 0).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactLawPoint {
    pub force: f64,
    pub compression: f64,
    pub slope: f64,
}

/// [`solve_contact_forces_from`] from the law points of a nearby earlier solve of the same
/// contacts, writing each solved force with its law point into `solved[..k]`, on up to `N`
/// contacts with working arrays of that size (a caller that knows it has few contacts, the
/// usual one or two, saves clearing arrays of [`MAX_CONTACTS`] on every solve).
///
/// Where every penetrating contact has a start with its law point, Newton starts from the
/// predicted forces F′ = F − J⁻¹ G(F), with G(F) = u_c(F) + α F − δ formed from the stored
/// u_c(F) and the new α, δ (only u_c's change with the contact's radius of curvature is
/// missed) and J = α + diag(u_c′(F)): the Newton step from the old forces without the residual
/// evaluation it needs. The solve then usually ends on its first step
/// ([`newton_on_active_set`]). Where the prediction has a non-positive force, Newton starts
/// from the old forces. The solution is unique: the start changes the iterations only.
pub fn solve_contact_forces_predicted<const N: usize>(
    overlap: &[f64],
    flexibility: &[[f64; N]; N],
    laws: &[NearContactLaw],
    settings: &ForceSolveSettings,
    start: &[ContactLawPoint],
    solved: &mut [ContactLawPoint],
) -> Result<()> {
    let k = overlap.len();
    check_problem(overlap, flexibility, laws, start, solved)?;
    let mut f = [0.0f64; N];
    let mut active = [false; N];
    start_active_set(overlap, flexibility, start, k, &mut f, &mut active)?;
    let delta_scale = overlap[..k].iter().fold(0.0f64, |m, d| m.max(d.abs()));
    if delta_scale == 0.0 {
        solved[..k].fill(ContactLawPoint::default());
        return Ok(());
    }
    let mut law = [(0.0, 0.0); N];
    let problem = Problem {
        overlap,
        flexibility,
        laws,
        settings,
    };
    // Each active-set change either removes a contact with negative force or adds the most
    // penetrating one; for a monotone problem this terminates in a few rounds.
    for _round in 0..(4 * N) {
        newton_on_active_set(&problem, &active, k, &mut f, &mut law)?;
        if let Some(i) = most_negative_loaded(&active, k, &f) {
            active[i] = false;
            f[i] = 0.0;
            continue;
        }
        match most_penetrating_unloaded(&problem, &active, k, &f, delta_scale) {
            Some(i) => active[i] = true,
            None => {
                write_solved(&active, k, &f, &law, solved);
                return Ok(());
            }
        }
    }
    Err(Error::NoConvergence {
        what: "active set of the contact-force solve (eqs 30–31)",
        iterations: 4 * N,
        residual: f64::NAN,
    })
}

/// An error unless the k = `overlap.len()` contacts fit `N`, each has a law, a start and a
/// slot in `solved`, and their overlaps and flexibilities are finite with α_ii > 0.
#[inline]
fn check_problem<const N: usize>(
    overlap: &[f64],
    flexibility: &[[f64; N]; N],
    laws: &[NearContactLaw],
    start: &[ContactLawPoint],
    solved: &[ContactLawPoint],
) -> Result<()> {
    let k = overlap.len();
    if k > N || laws.len() < k || solved.len() < k || start.len() < k {
        return Err(Error::out_of_range(
            "number of simultaneous contacts",
            k,
            format!("at most {N}, with a law and a force slot for each"),
        ));
    }
    for i in 0..k {
        if !overlap[i].is_finite() || (0..k).any(|j| !flexibility[i][j].is_finite()) {
            return Err(Error::NonFinite {
                quantity: format!("overlap or flexibility of contact {i} in the force solve"),
                time_s: f64::NAN,
                pinion_angle_deg: f64::NAN,
            });
        }
        if flexibility[i][i] <= 0.0 {
            return Err(Error::out_of_range(
                format!("flexibility α_{i}{i}"),
                flexibility[i][i],
                "> 0 m/N",
            ));
        }
    }
    Ok(())
}

/// The first active set (the penetrating contacts) and its start `f`: the predicted forces
/// ([`predict`]) where every penetrating contact has a started law point, else zero.
#[inline]
fn start_active_set<const N: usize>(
    overlap: &[f64],
    flexibility: &[[f64; N]; N],
    start: &[ContactLawPoint],
    k: usize,
    f: &mut [f64; N],
    active: &mut [bool; N],
) -> Result<()> {
    for i in 0..k {
        active[i] = overlap[i] > 0.0;
    }
    let started = |s: &ContactLawPoint| s.force > 0.0 && s.force.is_finite();
    if (0..k).all(|i| !active[i] || started(&start[i])) {
        for i in 0..k {
            f[i] = if active[i] { start[i].force } else { 0.0 };
        }
        predict(overlap, flexibility, start, active, k, f)?;
    }
    Ok(())
}

/// The active contact with the most negative (or zero) loaded force, if any.
#[inline]
fn most_negative_loaded<const N: usize>(
    active: &[bool; N],
    k: usize,
    f: &[f64; N],
) -> Option<usize> {
    let mut worst: Option<(usize, f64)> = None;
    for i in 0..k {
        if active[i] && f[i] <= 0.0 && worst.is_none_or(|(_, w)| f[i] < w) {
            worst = Some((i, f[i]));
        }
    }
    worst.map(|(i, _)| i)
}

/// The most penetrating unloaded contact, gap_i = Σ_j α_ij F_j − δ_i below −(relative
/// tolerance × `delta_scale`), if any.
#[inline]
fn most_penetrating_unloaded<const N: usize>(
    problem: &Problem<N>,
    active: &[bool; N],
    k: usize,
    f: &[f64; N],
    delta_scale: f64,
) -> Option<usize> {
    let Problem {
        overlap,
        flexibility,
        settings,
        ..
    } = *problem;
    let mut worst: Option<(usize, f64)> = None;
    for i in 0..k {
        if !active[i] {
            let gap: f64 = (0..k).map(|j| flexibility[i][j] * f[j]).sum::<f64>() - overlap[i];
            if gap < -settings.relative_tolerance * delta_scale
                && worst.is_none_or(|(_, w)| gap < w)
            {
                worst = Some((i, gap));
            }
        }
    }
    worst.map(|(i, _)| i)
}

/// The solution: each loaded contact's force with its law point, zero elsewhere.
#[inline]
fn write_solved<const N: usize>(
    active: &[bool; N],
    k: usize,
    f: &[f64; N],
    law: &[(f64, f64); N],
    solved: &mut [ContactLawPoint],
) {
    for i in 0..k {
        solved[i] = if active[i] && f[i] > 0.0 {
            ContactLawPoint {
                force: f[i],
                compression: law[i].0,
                slope: law[i].1,
            }
        } else {
            ContactLawPoint::default()
        };
    }
}

/// The predicted start of [`solve_contact_forces_predicted`]: `f` (the old forces on the active
/// set) moves to F − J⁻¹ G(F) where every active contact has a law point and the prediction
/// keeps every force positive; otherwise it stays.
fn predict<const N: usize>(
    overlap: &[f64],
    flexibility: &[[f64; N]; N],
    start: &[ContactLawPoint],
    active: &[bool; N],
    k: usize,
    f: &mut [f64; N],
) -> Result<()> {
    let mut idx = [0usize; N];
    let mut n = 0;
    for i in 0..k {
        if active[i] {
            if !(start[i].compression > 0.0 && start[i].slope > 0.0) {
                return Ok(());
            }
            idx[n] = i;
            n += 1;
        }
    }
    if n == 0 {
        return Ok(());
    }
    let mut m = [[0.0; N]; N];
    let mut step = [0.0; N];
    for a in 0..n {
        let i = idx[a];
        let s: f64 = (0..n).map(|b| flexibility[i][idx[b]] * f[idx[b]]).sum();
        step[a] = -(start[i].compression + s - overlap[i]);
        for b in 0..n {
            m[a][b] = flexibility[i][idx[b]];
        }
        m[a][a] += start[i].slope;
    }
    solve_linear(&mut m, &mut step, n)?;
    if (0..n).all(|a| f[idx[a]] + step[a] > 0.0) {
        for a in 0..n {
            f[idx[a]] += step[a];
        }
    }
    Ok(())
}

/// Largest relative size |ΔF_a|/F_a of a Newton step that may end the iteration unchecked
/// ([`newton_on_active_set`]): below it the third-order term of the residual's Taylor series is
/// under 1 % of the second-order one that the estimate keeps (u_c‴ ≈ 1.5 u_c″/F).
const UNCHECKED_STEP_LIMIT: f64 = 1e-2;

/// Newton on G(F_A) = u_c(F_A) + α_AA F_A − δ_A = 0 with F = 0 off the active set.
///
/// The flexibility term is linear, so a Newton step ΔF leaves the residual
/// G_a = u_c,a(F_a + ΔF_a) − u_c,a(F_a) − u_c,a′ ΔF_a = ½ u_c,a″ ΔF_a² + O(ΔF_a³) exactly, up to
/// rounding. Where that estimate is within half the tolerance (and every step small,
/// [`UNCHECKED_STEP_LIMIT`]), the step ends the iteration without evaluating the residual once
/// more: this saves the confirming evaluation that otherwise ends every solve.
fn newton_on_active_set<const N: usize>(
    problem: &Problem<N>,
    active: &[bool; N],
    k: usize,
    f: &mut [f64; N],
    law: &mut [(f64, f64); N],
) -> Result<()> {
    let Some(set) = ActiveSet::gather(problem, active, k, f, law) else {
        return Ok(());
    };
    let (n, idx) = (set.n, &set.idx);
    let mut m = [[0.0; N]; N];
    // Start from the linear solve with the Hertz term replaced by its secant at the force the
    // contact would carry alone, unless a previous round left positive forces.
    if (0..n).all(|a| f[idx[a]] <= 0.0) {
        set.secant_start(&mut m, f)?;
    }
    let tolerance = set.tolerance();
    let mut r = Residual::zero();
    let mut norm = set.residual(f, &mut r);
    if norm <= tolerance {
        set.finish(&r, None, law);
        return Ok(());
    }
    for _ in 0..problem.settings.max_newton_iterations {
        let mut step = [0.0; N];
        set.newton_step(&r, &mut m, &mut step)?;
        if set.step_ends_unchecked(f, &r, &step, tolerance) {
            for a in 0..n {
                f[idx[a]] += step[a];
            }
            set.finish(&r, Some(&step), law);
            return Ok(());
        }
        norm = set.backtrack(f, &step, norm, &mut r);
        if !norm.is_finite() {
            break;
        }
        if norm <= tolerance {
            set.finish(&r, None, law);
            return Ok(());
        }
    }
    Err(Error::NoConvergence {
        what: "Newton iteration of the contact-force solve (eq 30)",
        iterations: problem.settings.max_newton_iterations,
        residual: norm,
    })
}

/// The active set of one [`newton_on_active_set`]: its n contacts' indices into the problem.
struct ActiveSet<'a, const N: usize> {
    problem: &'a Problem<'a, N>,
    idx: [usize; N],
    n: usize,
}

impl<'a, const N: usize> ActiveSet<'a, N> {
    /// The active contacts among the first k, with `law` cleared and `f` zeroed off the set;
    /// none where the set is empty.
    #[inline]
    fn gather(
        problem: &'a Problem<'a, N>,
        active: &[bool; N],
        k: usize,
        f: &mut [f64; N],
        law: &mut [(f64, f64); N],
    ) -> Option<Self> {
        let mut idx = [0usize; N];
        let mut n = 0;
        for i in 0..k {
            law[i] = (0.0, 0.0);
            if active[i] {
                idx[n] = i;
                n += 1;
            } else {
                f[i] = 0.0;
            }
        }
        (n != 0).then_some(Self { problem, idx, n })
    }

    /// The secant start: the linear solve of α F + (u_c(F)/F) F = δ with each secant taken at
    /// the force the contact would carry alone (at least 1e-3 N), into `f`.
    #[inline]
    fn secant_start(&self, m: &mut [[f64; N]; N], f: &mut [f64; N]) -> Result<()> {
        let Problem {
            overlap,
            flexibility,
            laws,
            ..
        } = *self.problem;
        let (n, idx) = (self.n, &self.idx);
        let mut rhs = [0.0; N];
        for a in 0..n {
            let i = idx[a];
            let f_alone = overlap[i].max(0.0) / flexibility[i][i];
            let (u, _) = laws[i].eval(f_alone.max(1e-3));
            let secant = u / f_alone.max(1e-3);
            for b in 0..n {
                m[a][b] = flexibility[i][idx[b]];
            }
            m[a][a] += secant;
            rhs[a] = overlap[i];
        }
        solve_linear(m, &mut rhs, n)?;
        for a in 0..n {
            f[idx[a]] = rhs[a];
        }
        Ok(())
    }

    /// The tolerance on |G|: the relative tolerance of the largest active overlap.
    #[inline]
    fn tolerance(&self) -> f64 {
        let (n, idx, overlap) = (self.n, &self.idx, self.problem.overlap);
        self.problem.settings.relative_tolerance
            * (0..n).fold(0.0f64, |m, a| m.max(overlap[idx[a]].abs()))
    }

    /// The residual G and u_c, u_c′, u_c″ at f; returns max |G|.
    #[inline]
    fn residual(&self, f: &[f64; N], r: &mut Residual<N>) -> f64 {
        let Problem {
            overlap,
            flexibility,
            laws,
            ..
        } = *self.problem;
        let (n, idx) = (self.n, &self.idx);
        let mut norm = 0.0f64;
        for a in 0..n {
            let i = idx[a];
            let (u, du, d2u) = laws[i].eval_with_curvature(f[i]);
            let s: f64 = (0..n).map(|b| flexibility[i][idx[b]] * f[idx[b]]).sum();
            r.g[a] = u + s - overlap[i];
            (r.u[a], r.du[a], r.d2u[a]) = (u, du, d2u);
            norm = norm.max(r.g[a].abs());
        }
        norm
    }

    /// The law points at the end: at the last residual's forces, or a step past them (to second
    /// order, the step's own residual estimate).
    #[inline]
    fn finish(&self, r: &Residual<N>, step: Option<&[f64; N]>, law: &mut [(f64, f64); N]) {
        let (n, idx) = (self.n, &self.idx);
        for a in 0..n {
            let d = step.map_or(0.0, |s| s[a]);
            law[idx[a]] = (
                r.u[a] + r.du[a] * d + 0.5 * r.d2u[a] * d * d,
                r.du[a] + r.d2u[a] * d,
            );
        }
    }

    /// The Newton step J⁻¹(−G), J = α_AA + diag(u_c′), at the residual `r`, into `step`.
    #[inline]
    fn newton_step(
        &self,
        r: &Residual<N>,
        m: &mut [[f64; N]; N],
        step: &mut [f64; N],
    ) -> Result<()> {
        let (n, idx, flexibility) = (self.n, &self.idx, self.problem.flexibility);
        for a in 0..n {
            for b in 0..n {
                m[a][b] = flexibility[idx[a]][idx[b]];
            }
            m[a][a] += r.du[a];
            step[a] = -r.g[a];
        }
        solve_linear(m, step, n)
    }

    /// Whether `step` from `f` ends the iteration unchecked: every step small
    /// ([`UNCHECKED_STEP_LIMIT`]) and the residual it leaves (see [`newton_on_active_set`])
    /// within half the tolerance.
    #[inline]
    fn step_ends_unchecked(
        &self,
        f: &[f64; N],
        r: &Residual<N>,
        step: &[f64; N],
        tolerance: f64,
    ) -> bool {
        let (n, idx) = (self.n, &self.idx);
        // The residual the step leaves (doc above), where every step is small.
        let left = (0..n).try_fold(0.0f64, |worst, a| {
            let (fa, da) = (f[idx[a]], step[a]);
            (fa > 0.0 && da.abs() <= UNCHECKED_STEP_LIMIT * fa)
                .then(|| worst.max(0.5 * r.d2u[a].abs() * da * da))
        });
        left.is_some_and(|left| left <= 0.5 * tolerance)
    }

    /// Backtracking on the max-norm of the residual: `f` moves along `step`, halved until the
    /// residual falls below `norm` (or the step below 1e-4 of it); `r` and the returned norm
    /// are the residual there.
    #[inline]
    fn backtrack(&self, f: &mut [f64; N], step: &[f64; N], norm: f64, r: &mut Residual<N>) -> f64 {
        let (n, idx) = (self.n, &self.idx);
        let mut lambda = 1.0;
        let mut trial = *f;
        let mut rt = Residual::zero();
        let mut nt;
        loop {
            for a in 0..n {
                trial[idx[a]] = f[idx[a]] + lambda * step[a];
            }
            nt = self.residual(&trial, &mut rt);
            if nt < norm || lambda < 1e-4 {
                break;
            }
            lambda *= 0.5;
        }
        *f = trial;
        *r = rt;
        nt
    }
}

/// The data of one solve of eqs 30–31 (see [`solve_contact_forces`]).
#[derive(Clone, Copy)]
struct Problem<'a, const N: usize> {
    overlap: &'a [f64],
    flexibility: &'a [[f64; N]; N],
    laws: &'a [NearContactLaw],
    settings: &'a ForceSolveSettings,
}

/// The residual G of eq 30 on the active set, with u_c and its first two derivatives, at one
/// set of forces (indexed like the active set).
#[derive(Debug, Clone, Copy)]
struct Residual<const N: usize> {
    g: [f64; N],
    u: [f64; N],
    du: [f64; N],
    d2u: [f64; N],
}

impl<const N: usize> Residual<N> {
    fn zero() -> Self {
        Self {
            g: [0.0; N],
            u: [0.0; N],
            du: [0.0; N],
            d2u: [0.0; N],
        }
    }
}

/// Solves the leading n × n block of `m` for `rhs` (the solution replaces it): one and two
/// unknowns, the force solve's usual sizes, in closed form, more by [`dense_solve`]. The
/// matrices here are symmetric positive definite up to the tables' interpolation (α plus a
/// non-negative diagonal), so Cramer's rule for two is as accurate as elimination.
fn solve_linear<const N: usize>(m: &mut [[f64; N]; N], rhs: &mut [f64; N], n: usize) -> Result<()> {
    let invertible = |d: f64| d != 0.0 && d.is_finite();
    match n {
        1 => {
            if !invertible(m[0][0]) {
                return Err(FeError::SingularFlexibility { column: 0 }.into());
            }
            rhs[0] /= m[0][0];
            Ok(())
        }
        2 => {
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            if !invertible(det) {
                return dense_solve(m, rhs, n);
            }
            let (r0, r1) = (rhs[0], rhs[1]);
            rhs[0] = (r0 * m[1][1] - m[0][1] * r1) / det;
            rhs[1] = (m[0][0] * r1 - m[1][0] * r0) / det;
            Ok(())
        }
        _ => dense_solve(m, rhs, n),
    }
}

/// Gaussian elimination with partial pivoting on the leading n × n block; the solution replaces
/// `rhs`.
fn dense_solve<const N: usize>(m: &mut [[f64; N]; N], rhs: &mut [f64; N], n: usize) -> Result<()> {
    for c in 0..n {
        let p = (c..n)
            .max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))
            .unwrap_or(c);
        if m[p][c] == 0.0 || !m[p][c].is_finite() {
            return Err(FeError::SingularFlexibility { column: c }.into());
        }
        m.swap(c, p);
        rhs.swap(c, p);
        let (top, bottom) = m.split_at_mut(c + 1);
        let pivot = &top[c];
        for (k, row) in bottom[..n - c - 1].iter_mut().enumerate() {
            let l = row[c] / pivot[c];
            for (x, p) in row[c..n].iter_mut().zip(&pivot[c..n]) {
                *x -= l * p;
            }
            rhs[c + 1 + k] -= l * rhs[c];
        }
    }
    for c in (0..n).rev() {
        let s: f64 = ((c + 1)..n).map(|j| m[c][j] * rhs[j]).sum();
        rhs[c] = (rhs[c] - s) / m[c][c];
    }
    Ok(())
}
