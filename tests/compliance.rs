//! Checks of the compliance module against independent numbers: the FE core against exact
//! linear fields (patch test) and beam theory, the Hertz term against quadrature of the Hertz
//! stresses, the force solve against its own residual and complementarity conditions.

use gearscope::compliance::fe::{FeModel, Mesh};
use gearscope::compliance::hertz::{
    compression, compression_with_curvature, half_width, HertzMaterial,
};
use gearscope::compliance::mesh::{mesh_polygon, PolygonMesh};
use gearscope::compliance::solve::{
    solve_contact_forces, solve_contact_forces_from, solve_contact_forces_predicted,
    ContactLawPoint, ForceSolveSettings, NearContactLaw, MAX_CONTACTS,
};
use gearscope::params::{MaterialParams, PlaneModel};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod common;

/// Counts heap allocations per thread, so a test can show a hot path allocates nothing.
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations() -> usize {
    ALLOCATIONS.with(|n| n.get())
}

/// Closed rectangle [0, lx] × [−ly/2, ly/2] polygon with `nx`, `ny` segments per side, CCW.
fn rectangle(lx: f64, ly: f64, nx: usize, ny: usize) -> Vec<[f64; 2]> {
    let mut p = Vec::new();
    for i in 0..nx {
        p.push([lx * i as f64 / nx as f64, -ly / 2.0]);
    }
    for j in 0..ny {
        p.push([lx, -ly / 2.0 + ly * j as f64 / ny as f64]);
    }
    for i in 0..nx {
        p.push([lx - lx * i as f64 / nx as f64, ly / 2.0]);
    }
    for j in 0..ny {
        p.push([0.0, ly / 2.0 - ly * j as f64 / ny as f64]);
    }
    p
}

/// Consistent nodal loads of a traction t(y) [N/m² · thickness] on the boundary segments of the
/// polygon for which `on(a, b)` holds (3-point Gauss on each quadratic edge).
fn edge_loads(
    pm: &PolygonMesh,
    polygon: &[[f64; 2]],
    thickness: f64,
    on: impl Fn([f64; 2], [f64; 2]) -> bool,
    traction: impl Fn([f64; 2]) -> [f64; 2],
) -> Vec<(usize, [f64; 2])> {
    let mut out = Vec::new();
    let n = polygon.len();
    let gauss = [
        (-(0.6f64).sqrt(), 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        ((0.6f64).sqrt(), 5.0 / 9.0),
    ];
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        if !on(a, b) {
            continue;
        }
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let nodes = [
            pm.boundary_nodes[i],
            pm.boundary_nodes[(i + 1) % n],
            pm.boundary_mid_nodes[i],
        ];
        for (xi, w) in gauss {
            let shape = [xi * (xi - 1.0) / 2.0, xi * (xi + 1.0) / 2.0, 1.0 - xi * xi];
            let t = (xi + 1.0) / 2.0;
            let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let tr = traction(p);
            for k in 0..3 {
                let f = w * len / 2.0 * thickness * shape[k];
                out.push((nodes[k], [f * tr[0], f * tr[1]]));
            }
        }
    }
    out
}

fn steel(plane_model: PlaneModel) -> MaterialParams {
    MaterialParams {
        youngs_modulus: 206e9,
        poisson_ratio: 0.3,
        plane_model,
    }
}

#[test]
fn uniform_tension_is_reproduced_exactly_on_an_irregular_quadratic_mesh() {
    // Patch test: a unit square under σ_x = p, u_x = 0 on x = 0, v = 0 at one corner. The exact
    // field is linear, u = p x/E', v = −ν' p y/E' (plane strain: E' = E/(1−ν²), ν' = ν/(1−ν)), which
    // T6 elements reproduce to round-off. The mesh is irregular (Delaunay refinement of an unevenly
    // divided boundary). Tolerance 1e-9 relative: the condition number of K times machine epsilon.
    let polygon = {
        let mut p = rectangle(1.0, 1.0, 3, 5);
        p.iter_mut().for_each(|q| q[1] += 0.5);
        p
    };
    for plane in [PlaneModel::PlaneStrain, PlaneModel::PlaneStress] {
        let material = steel(plane);
        let pm = mesh_polygon(&polygon, 0.01, 25.0).unwrap();
        let mut fixed = Vec::new();
        for (i, &n) in pm.boundary_nodes.iter().enumerate() {
            if polygon[i][0] == 0.0 {
                fixed.push((n, 0));
                if polygon[i][1] == 0.0 {
                    fixed.push((n, 1));
                }
            }
        }
        for (i, &n) in pm.boundary_mid_nodes.iter().enumerate() {
            if polygon[i][0] == 0.0 && polygon[(i + 1) % polygon.len()][0] == 0.0 {
                fixed.push((n, 0));
            }
        }
        let p = 1e8;
        let thickness = 0.025;
        let loads = edge_loads(
            &pm,
            &polygon,
            thickness,
            |a, b| a[0] == 1.0 && b[0] == 1.0,
            |_| [p, 0.0],
        );
        let model =
            FeModel::with_fixed_dofs(pm.mesh.clone(), &material, thickness, &fixed).unwrap();
        let mut f = model.zero_loads(1);
        for (n, v) in loads {
            model.add_nodal_force(&mut f, 0, n, v);
        }
        model.solve_in_place(&mut f);
        let (e, nu) = match plane {
            PlaneModel::PlaneStrain => (206e9 / (1.0 - 0.09), 0.3 / 0.7),
            PlaneModel::PlaneStress => (206e9, 0.3),
        };
        let scale = p / e;
        let mut worst = 0.0f64;
        for (n, x) in model.mesh.nodes.iter().enumerate() {
            let u = model.nodal_displacement(&f, 0, n);
            worst = worst
                .max((u[0] - p * x[0] / e).abs() / scale)
                .max((u[1] + nu * p * x[1] / e).abs() / scale);
        }
        assert!(
            model.mesh.elements.len() > 50,
            "mesh is irregular and not trivial"
        );
        assert!(
            worst < 1e-9,
            "{plane:?}: worst relative nodal error {worst:e}"
        );
    }
}

fn cantilever_tip_deflection(max_area: f64, segments: usize) -> (f64, f64) {
    // Plane stress, L = 10, H = 1, clamped at x = 0, parabolic shear of resultant P at x = L.
    let (l, h, t) = (10.0, 1.0, 0.1);
    let polygon = rectangle(l, h, 10 * segments, segments);
    let pm = mesh_polygon(&polygon, max_area, 28.0).unwrap();
    let material = steel(PlaneModel::PlaneStress);
    let mut clamped = Vec::new();
    for (i, &n) in pm.boundary_nodes.iter().enumerate() {
        if polygon[i][0] == 0.0 {
            clamped.push(n);
        }
    }
    for (i, &n) in pm.boundary_mid_nodes.iter().enumerate() {
        if polygon[i][0] == 0.0 && polygon[(i + 1) % polygon.len()][0] == 0.0 {
            clamped.push(n);
        }
    }
    let p = 1000.0;
    let area = h * t;
    let loads = edge_loads(
        &pm,
        &polygon,
        t,
        |a, b| a[0] == l && b[0] == l,
        |q| [0.0, -1.5 * p / area * (1.0 - (2.0 * q[1] / h).powi(2))],
    );
    let model = FeModel::new(pm.mesh.clone(), &material, t, &clamped).unwrap();
    let mut f = model.zero_loads(1);
    for (n, v) in loads {
        model.add_nodal_force(&mut f, 0, n, v);
    }
    model.solve_in_place(&mut f);
    let tip = model.mesh.locate([l, 0.0]).unwrap();
    let v = -model.displacement_at(&f, 0, &tip)[1];
    // Timoshenko beam: PL³/(3EI) + PL/(κGA), κ = 10(1+ν)/(12+11ν) (Cowper, rectangle).
    let (e, nu) = (206e9, 0.3);
    let i = t * h.powi(3) / 12.0;
    let g = e / (2.0 * (1.0 + nu));
    let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    let timoshenko = p * l.powi(3) / (3.0 * e * i) + p * l / (kappa * g * area);
    (v, timoshenko)
}

#[test]
fn cantilever_tip_deflection_matches_timoshenko_beam_theory_within_one_percent() {
    // L/H = 10: shear is 0.7 % of the deflection, so the choice of κ (Cowper vs 5/6) moves the
    // reference by < 0.05 %; the fully clamped end (no Poisson contraction there) stiffens the
    // plate by O(ν H/L)·(shear part) – both far inside the 1 % the issue asks for.
    let (v, reference) = cantilever_tip_deflection(0.02, 4);
    let rel = (v - reference).abs() / reference;
    eprintln!("cantilever: FE {v:e} m, Timoshenko {reference:e} m, relative {rel:e}");
    assert!(
        rel < 0.01,
        "FE {v:e} m vs Timoshenko {reference:e} m ({rel:e})"
    );
}

#[test]
fn hertz_compression_equals_quadrature_of_the_hertz_axis_strains() {
    // Independent route: integrate ε_z(z) = [(1−ν²)σ_z − ν(1+ν)σ_x]/E from 0 to h with the Hertz
    // axis stresses of Johnson (Contact Mechanics, eq 4.49), composite Gauss–Legendre in asinh-
    // stretched z (σ varies on the scale b ≪ h). 400 × 5 nodes resolve it to ~1e-12.
    let material = steel(PlaneModel::PlaneStrain);
    let hm = HertzMaterial::new(&material);
    let (face, radius) = (0.025, 8.5e-3);
    for (force, depth) in [
        (21_000.0, 0.5e-3),
        (500.0, 0.5e-3),
        (21_000.0, 2e-3),
        (5.0, 0.1e-3),
    ] {
        let b = half_width(force, radius, &hm, face);
        let p0 = 2.0 * force / (std::f64::consts::PI * b * face);
        let (e, nu) = (206e9, 0.3);
        let strain = |z: f64| {
            let r = (b * b + z * z).sqrt();
            let sz = -p0 * b / r;
            let sx = -p0 * ((b * b + 2.0 * z * z) / (b * r) - 2.0 * z / b);
            -((1.0 - nu * nu) * sz - nu * (1.0 + nu) * sx) / e
        };
        // z = b sinh(w), dz = b cosh(w) dw
        let w_max = (depth / b).asinh();
        let nodes = [
            (-0.906_179_845_938_664, 0.236_926_885_056_189),
            (-0.538_469_310_105_683, 0.478_628_670_499_366),
            (0.0, 0.568_888_888_888_889),
            (0.538_469_310_105_683, 0.478_628_670_499_366),
            (0.906_179_845_938_664, 0.236_926_885_056_189),
        ];
        let m = 400;
        let mut integral = 0.0;
        for k in 0..m {
            let (w0, w1) = (
                w_max * k as f64 / m as f64,
                w_max * (k + 1) as f64 / m as f64,
            );
            for (x, wt) in nodes {
                let w = 0.5 * (w0 + w1) + 0.5 * (w1 - w0) * x;
                integral += 0.5 * (w1 - w0) * wt * strain(b * w.sinh()) * b * w.cosh();
            }
        }
        let (u, du) = compression(force, depth, radius, &hm, face);
        assert!(
            (u - integral).abs() < 1e-9 * integral,
            "F = {force}, h = {depth}: closed form {u:e} vs quadrature {integral:e}"
        );
        // The derivative against a central difference (step 1e-4 F, error ~ 1e-8 relative).
        let d_force = 1e-4 * force;
        let fd = (compression(force + d_force, depth, radius, &hm, face).0
            - compression(force - d_force, depth, radius, &hm, face).0)
            / (2.0 * d_force);
        assert!(
            (du - fd).abs() < 1e-6 * fd,
            "du/d_force {du:e} vs difference {fd:e}"
        );
        // The second derivative (the force solve's residual estimate) against a central
        // difference of the first: step 1e-3 F, truncation ~ (1e-3)² relative, rounding
        // ~ 1e-16 du/(1e-3 F |u″|) ≈ 1e-12.
        let d2u = compression_with_curvature(force, depth, radius, &hm, face).d2u;
        let d_force = 1e-3 * force;
        let fd2 = (compression(force + d_force, depth, radius, &hm, face).1
            - compression(force - d_force, depth, radius, &hm, face).1)
            / (2.0 * d_force);
        assert!(
            d2u < 0.0 && (d2u - fd2).abs() < 1e-5 * fd2.abs(),
            "d2u/d_force2 {d2u:e} vs difference {fd2:e}"
        );
    }
}

fn law() -> NearContactLaw {
    NearContactLaw {
        radius: 8.5e-3,
        depth_pinion: 0.5e-3,
        depth_gear: 0.5e-3,
        face_width: 0.025,
        material: HertzMaterial::new(&steel(PlaneModel::PlaneStrain)),
    }
}

fn residual_check(overlap: &[f64], flex: &[[f64; MAX_CONTACTS]; MAX_CONTACTS], forces: &[f64]) {
    let k = overlap.len();
    let l = law();
    for i in 0..k {
        assert!(forces[i] >= 0.0, "force {i} = {} is negative", forces[i]);
        let s: f64 = (0..k).map(|j| flex[i][j] * forces[j]).sum();
        if forces[i] > 0.0 {
            let r = l.eval(forces[i]).0 + s - overlap[i];
            assert!(
                r.abs() <= 1e-9 * overlap[i].abs(),
                "eq 30 residual of loaded contact {i}: {r:e}"
            );
        } else {
            assert!(
                s - overlap[i] >= -1e-9 * overlap[i].abs(),
                "unloaded contact {i} penetrates"
            );
        }
    }
}

#[test]
fn one_contact_force_satisfies_eq_30_to_1e_9() {
    let mut flex = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    flex[0][0] = 3.0e-9; // m/N, of the order of a tooth pair
    let mut f = [0.0; 1];
    for delta in [1e-12, 1e-10, 1e-8, 1e-6, 7e-5] {
        solve_contact_forces(
            &[delta],
            &flex,
            &[law()],
            &ForceSolveSettings::default(),
            &mut f,
        )
        .unwrap();
        residual_check(&[delta], &flex, &f);
        assert!(f[0] > 0.0);
    }
}

#[test]
fn three_contacts_share_the_load_and_an_overlapped_but_shielded_one_carries_none() {
    // Coupled flexibilities (symmetric, diagonally dominant as neighbour teeth give them).
    let mut flex = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    let a = [
        [3.0e-9, 0.8e-9, 0.1e-9],
        [0.8e-9, 2.5e-9, 0.9e-9],
        [0.1e-9, 0.9e-9, 3.2e-9],
    ];
    for i in 0..3 {
        for j in 0..3 {
            flex[i][j] = a[i][j];
        }
    }
    let laws = [law(); 3];
    let mut f = [0.0; 3];
    // All three overlapped and loaded.
    let delta = [60e-6, 70e-6, 55e-6];
    solve_contact_forces(&delta, &flex, &laws, &ForceSolveSettings::default(), &mut f).unwrap();
    residual_check(&delta, &flex, &f);
    assert!(f.iter().all(|&x| x > 0.0));
    // The third overlaps slightly, but its neighbour's load deflects it out of contact.
    let delta = [60e-6, 70e-6, 1e-6];
    solve_contact_forces(&delta, &flex, &laws, &ForceSolveSettings::default(), &mut f).unwrap();
    residual_check(&delta, &flex, &f);
    assert_eq!(f[2], 0.0, "overlapped but unloaded");
    assert!(f[0] > 0.0 && f[1] > 0.0);
    // A negative overlap never carries load.
    let delta = [-1e-6, 50e-6, 40e-6];
    solve_contact_forces(&delta, &flex, &laws, &ForceSolveSettings::default(), &mut f).unwrap();
    residual_check(&delta, &flex, &f);
    assert_eq!(f[0], 0.0);
}

#[test]
fn a_warm_started_solve_meets_eq_30_to_1e_9_and_the_strict_solution() {
    // Started near its solution (a nearby stage's forces, or predicted from its law points),
    // the solve may end on a Newton step whose residual it estimates (½ u_c″ ΔF²) instead of
    // evaluating: the residual must still be within 1e-9 of the overlap, and the forces those
    // of a solve to 1e-13.
    let mut flex = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    let a = [[3.0e-9, 0.8e-9], [0.8e-9, 2.5e-9]];
    for i in 0..2 {
        for j in 0..2 {
            flex[i][j] = a[i][j];
        }
    }
    let laws = [law(); 2];
    let strict = ForceSolveSettings {
        relative_tolerance: 1e-13,
        ..ForceSolveSettings::default()
    };
    for delta in [[60e-6, 70e-6], [2e-6, 40e-6], [30e-6, 0.05e-6]] {
        let mut reference = [0.0; 2];
        solve_contact_forces(&delta, &flex, &laws, &strict, &mut reference).unwrap();
        for off in [3e-2, 1e-3, 1e-5, 0.0] {
            let start = [reference[0] * (1.0 + off), reference[1] * (1.0 - off)];
            let mut f = [0.0; 2];
            solve_contact_forces_from(
                &delta,
                &flex,
                &laws,
                &ForceSolveSettings::default(),
                &start,
                &mut f,
            )
            .unwrap();
            residual_check(&delta, &flex, &f);
            for i in 0..2 {
                assert!(
                    (f[i] - reference[i]).abs() <= 1e-8 * reference[i],
                    "δ {delta:?}, start off by {off}: F_{i} {} against {}",
                    f[i],
                    reference[i]
                );
            }
            // Predicted from the law points of a solve at overlaps `off` apart (a nearby
            // stage: the same radii here, so the prediction is one exact Newton step).
            let nearby = [delta[0] * (1.0 + off), delta[1] * (1.0 - off)];
            let mut points = [ContactLawPoint::default(); 2];
            let none = [ContactLawPoint::default(); 2];
            let settings = ForceSolveSettings::default();
            solve_contact_forces_predicted(&nearby, &flex, &laws, &settings, &none, &mut points)
                .unwrap();
            let mut solved = [ContactLawPoint::default(); 2];
            solve_contact_forces_predicted(&delta, &flex, &laws, &settings, &points, &mut solved)
                .unwrap();
            let f = solved.map(|p| p.force);
            residual_check(&delta, &flex, &f);
            for i in 0..2 {
                assert!(
                    (f[i] - reference[i]).abs() <= 1e-8 * reference[i],
                    "δ {delta:?}, predicted from {off} off: F_{i} {} against {}",
                    f[i],
                    reference[i]
                );
                // The law point handed on is the law at the solved force (none without one).
                if f[i] == 0.0 {
                    assert_eq!(solved[i], ContactLawPoint::default());
                    continue;
                }
                let (u, du) = laws[i].eval(f[i]);
                assert!(
                    (solved[i].compression - u).abs() <= 1e-9 * u
                        && (solved[i].slope - du).abs() <= 1e-6 * du,
                    "law point {:?} against u_c {u:e}, u_c′ {du:e}",
                    solved[i]
                );
            }
        }
    }
}

#[allow(dead_code)]
fn _mesh_type_is_public(_: Mesh) {}

// ---------------------------------------------------------------------------------------------
// The gear model (paper set, Table 1).

use gearscope::compliance::flexibility_table::{build_table, BuiltModel};
use gearscope::compliance::hertz::effective_radius;
use gearscope::compliance::stiffness::{
    iso6336_stiffness, mesh_cycle, static_mesh_point, stiffness_summary,
};
use gearscope::compliance::{ComplianceSettings, FeMesh, MeshForceModel};
use gearscope::contact::BearingDeflection;
use gearscope::geometry::{GearPair, ToothProfile};
use gearscope::Params;

use common::no_cache;

/// A coarse mesh for tests that check bookkeeping, not accuracy.
fn coarse() -> ComplianceSettings {
    ComplianceSettings {
        flank_segment: 0.3e-3,
        surface_segment: 1.0e-3,
        max_element_area: 8e-6,
        involute_points: 13,
        rounding_points: 4,
        ..no_cache()
    }
}

fn paper_pinion(settings: &ComplianceSettings, params: &Params) -> (ToothProfile, BuiltModel) {
    let pair = GearPair::new(params);
    let profile = ToothProfile::new(&pair.pinion).unwrap();
    let built = build_table(
        &profile,
        &params.material,
        pair.face_width,
        params.pinion.shaft_radius,
        settings,
    )
    .unwrap();
    (profile, built)
}

/// Pitch-point flank coordinate and roll length of the pinion.
fn pitch_point(params: &Params) -> (f64, f64) {
    let pair = GearPair::new(params);
    let g = pair.pinion.base_radius;
    let rho = g * pair.working_pressure_angle.tan();
    (rho * rho / (2.0 * g), rho)
}

/// Single-pair compliance at the pitch point for force F: 2 (α(0,s,s) + u_c(F)/F) (identical gears).
fn pitch_pair_compliance(params: &Params, settings: &ComplianceSettings, force: f64) -> f64 {
    let (_, built) = paper_pinion(settings, params);
    let (s, rho) = pitch_point(params);
    let hm = HertzMaterial::new(&params.material);
    let u = compression(
        force,
        settings.depth,
        effective_radius(rho, rho),
        &hm,
        0.025,
    )
    .0;
    2.0 * (built.table.self_flexibility(s) + u / force)
}

#[test]
fn flexibilities_obey_maxwell_betti_reciprocity_to_1e_6() {
    // Betti: the depth-h displacement at j along n_j under a unit surface force at i equals the
    // surface displacement at i along n_i under a unit force at the depth point j. Both come
    // from K⁻¹ (symmetric), so they agree to the solver's round-off; 1e-6 relative leaves room
    // for the interpolation weights of the depth point (exact arithmetic otherwise).
    let params = Params::default();
    let (profile, b) = paper_pinion(&coarse(), &params);
    let n = b.table.grid.len();
    let pitch = 2.0 * std::f64::consts::PI / 20.0;
    let positions = b.table.grid.positions();
    let cases = [
        (1i32, 2usize, 9usize),
        (0, 3, 8),
        (-1, 10, 1),
        (2, 6, 6),
        (-2, 0, n - 1),
    ];
    let mut loads = b.model.zero_loads(cases.len());
    for (c, &(delta, _, j)) in cases.iter().enumerate() {
        let nrm = profile.flank_point_tooth_frame(positions[j]).normal;
        let (sn, cs) = (f64::from(delta) * pitch).sin_cos();
        let nrm = [cs * nrm[0] - sn * nrm[1], sn * nrm[0] + cs * nrm[1]];
        let at = &b.eval_points[(delta + 2) as usize][j];
        b.model
            .add_point_force(&mut loads, c, at, [-nrm[0], -nrm[1]]);
    }
    b.model.solve_in_place(&mut loads);
    for (c, &(delta, i, j)) in cases.iter().enumerate() {
        let nrm = profile.flank_point_tooth_frame(positions[i]).normal;
        let d = b.model.nodal_displacement(&loads, c, b.load_nodes[i]);
        let reciprocal = -(d[0] * nrm[0] + d[1] * nrm[1]);
        let table = b.table.flexibility(delta, positions[i], positions[j]);
        let rel = (table - reciprocal).abs() / table.abs();
        assert!(
            rel < 1e-6,
            "Δ = {delta}, i = {i}, j = {j}: α = {table:e} vs reciprocal {reciprocal:e} ({rel:e})"
        );
    }
}

#[test]
fn single_pair_compliance_changes_less_than_one_percent_between_the_two_finest_meshes() {
    // Default mesh (flank segments 0.1 mm, body ≤ 2 mm²) against one halved in size (0.05 mm,
    // ≤ 1 mm²), at the pitch point under the paper's load M_brake / g = 21.3 kN.
    let params = Params::default();
    let fine = no_cache();
    let finer = ComplianceSettings {
        flank_segment: 0.05e-3,
        surface_segment: 0.25e-3,
        max_element_area: 1e-6,
        ..no_cache()
    };
    let f = 1000.0 / GearPair::new(&params).gear.base_radius;
    let (c1, c2) = (
        pitch_pair_compliance(&params, &fine, f),
        pitch_pair_compliance(&params, &finer, f),
    );
    let rel = (c1 - c2).abs() / c2;
    eprintln!("pitch-point pair compliance: {c1:e} vs {c2:e} m/N ({rel:e})");
    assert!(rel < 0.01, "compliance {c1:e} vs {c2:e} m/N ({rel:e})");
}

#[test]
fn total_compliance_is_independent_of_the_evaluation_depth_within_two_percent() {
    // FE at depth h plus u_c(h): the top layer moves from one to the other as h changes. At the
    // paper load b = 0.28 mm at the pitch point; h from 0.3 mm (≈ b, where the FE still resolves
    // the near field with 0.1 mm elements) to 0.8 mm (≈ a tenth of the 7.7 mm tooth thickness).
    let params = Params::default();
    let f = 1000.0 / GearPair::new(&params).gear.base_radius;
    let c: Vec<f64> = [0.3e-3, 0.5e-3, 0.8e-3]
        .iter()
        .map(|&h| {
            let st = ComplianceSettings {
                depth: h,
                ..no_cache()
            };
            pitch_pair_compliance(&params, &st, f)
        })
        .collect();
    let (lo, hi) = c
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    eprintln!(
        "compliance at h = 0.3, 0.5, 0.8 mm: {c:?} (spread {:e})",
        (hi - lo) / lo
    );
    assert!((hi - lo) / lo < 0.02, "compliances over h: {c:?}");
}

#[test]
fn interpolated_flexibilities_match_a_table_built_on_the_midpoints() {
    // Cubic interpolation on the default grid (31 + 10 points) against FE values computed at the
    // mid-points (a 2N−1 grid on the same mesh settings, whose meshes differ only by the
    // extra load vertices). Catmull–Rom error is O(Δs³ α'''); 1 % bounds it where α rises
    // fastest, at the top of the involute.
    let params = Params::default();
    let st = no_cache();
    let fine_grid = ComplianceSettings {
        involute_points: 2 * st.involute_points - 1,
        rounding_points: 2 * st.rounding_points - 1,
        ..st.clone()
    };
    let (_, a) = paper_pinion(&st, &params);
    let (_, b) = paper_pinion(&fine_grid, &params);
    let pos = b.table.grid.positions();
    let mut worst = 0.0f64;
    for (k, &s) in pos.iter().enumerate().filter(|(k, _)| k % 2 == 1) {
        let direct = b.table.self_flexibility(s);
        let e = (a.table.self_flexibility(s) - direct).abs() / direct;
        worst = worst.max(e);
        let s2 = pos[(k + 7) % pos.len()];
        for delta in [-1, 1] {
            let direct = b.table.flexibility(delta, s, s2);
            worst = worst.max((a.table.flexibility(delta, s, s2) - direct).abs() / direct);
        }
    }
    eprintln!("worst relative interpolation error {worst:e}");
    assert!(worst < 0.01, "worst relative interpolation error {worst:e}");
}

#[test]
fn the_paper_set_mean_mesh_stiffness_is_within_twenty_percent_of_3e8() {
    // Paper §5: "a mean value of approximately c = 3 × 10⁸ N/m". Plane strain, shaft seat
    // radius 15 mm (the paper gives none; its mass and inertia describe solid discs). With the
    // 20 mm default the mean is 4.0e8, the ISO 6336-1 c_γα of this set (4.07e8): see the report.
    let mut params = Params::default();
    params.pinion.shaft_radius = 15e-3;
    params.gear.shaft_radius = 15e-3;
    let model = FeMesh::new(&params, &no_cache()).unwrap();
    let points = mesh_cycle(&model, 1000.0, 24).unwrap();
    let (min, mean, max) = stiffness_summary(&points);
    eprintln!("shaft 15 mm, plane strain: min {min:e} mean {mean:e} max {max:e} N/m");
    assert!(
        (mean - 3e8).abs() < 0.2 * 3e8,
        "mean {mean:e} (min {min:e}, max {max:e})"
    );
    // Every position balances the brake torque (the solve's own tolerance is 1e-11).
    for p in &points {
        let m: f64 = p
            .contacts
            .iter()
            .map(|c| c.force * c.contact.lever_arm_normal_gear)
            .sum();
        assert!((m - 1000.0).abs() < 1e-6 * 1000.0, "Σ F h_g = {m} N m");
        assert!(p.contacts.iter().all(|c| c.force >= 0.0));
        // Every contact of the loaded cycle lies on the tables' grids (no clamping).
        use gearscope::geometry::Member;
        for c in &p.contacts {
            for (m, s) in [
                (Member::Pinion, c.contact.flank_pinion),
                (Member::Gear, c.contact.flank_gear),
            ] {
                let g = &model.table(m).grid;
                assert!(
                    s >= g.s_start && s <= g.s_end + 1e-12,
                    "{m:?} contact at s = {s:e} outside [{:e}, {:e}]",
                    g.s_start,
                    g.s_end
                );
            }
        }
    }
    // The ISO figures are a cross-check only (printed by `gearscope stiffness`).
    let (c_prime, c_ga) = iso6336_stiffness(model.kinematics().pair(), 1.25);
    assert!(c_prime > 5.0 && c_ga > c_prime);
}

#[test]
fn single_contact_force_from_the_model_equals_the_scalar_solve_of_eq_30() {
    // At the pitch point only one pair touches: F solves α(F) F + u_c(F) = δ alone. Check the
    // model's force against that equation's residual computed here from the tables.
    let params = Params::default();
    let model = FeMesh::new(&params, &coarse()).unwrap();
    let p = static_mesh_point(&model, 0.0, 1000.0).unwrap();
    let loaded: Vec<_> = p.contacts.iter().filter(|c| c.force > 0.0).collect();
    assert_eq!(loaded.len(), 1);
    let c = loaded[0];
    let a = model.flexibility(&c.contact, &c.contact);
    let u = model.near_contact_law(&c.contact).eval(c.force).0;
    let r = a * c.force + u - c.contact.overlap;
    assert!(r.abs() < 1e-9 * c.contact.overlap, "residual {r:e}");
    // And through the trait, at the same configuration with the rigid gear lag.
    let kin = model.kinematics();
    let lag = p.transmission_error / kin.pair().gear.base_radius;
    let mut out = Vec::new();
    model
        .loaded_contacts(
            0.0,
            kin.rigid_gear_angle(0.0) - lag,
            &BearingDeflection::default(),
            &mut out,
        )
        .unwrap();
    let f: f64 = out.iter().map(|c| c.force).sum();
    assert!((f - c.force).abs() < 1e-6 * c.force);
}

#[test]
fn the_cache_returns_the_built_table_and_rebuilds_a_corrupt_or_stale_file() {
    let dir = tempfile::tempdir().unwrap();
    let params = Params::default();
    let st = ComplianceSettings {
        use_cache: true,
        cache_dir: Some(dir.path().to_path_buf()),
        ..coarse()
    };
    let first = FeMesh::new(&params, &st).unwrap();
    assert!(!first.origin[0].from_cache);
    let second = FeMesh::new(&params, &st).unwrap();
    assert!(second.origin[0].from_cache && second.origin[1].from_cache);
    use gearscope::geometry::Member;
    // Bit for bit: a run with a warm cache must give the same numbers as one that built the
    // tables (serde_json's float_roundtrip parser; the default one can be an ulp off).
    for member in [Member::Pinion, Member::Gear] {
        assert!(
            first.table(member) == second.table(member),
            "the cached {member:?} table differs from the built one"
        );
    }
    // Corrupt every file: flip one byte in the payload.
    for e in std::fs::read_dir(dir.path()).unwrap() {
        let p = e.unwrap().path();
        let mut bytes = std::fs::read(&p).unwrap();
        let k = bytes.len() - 10;
        bytes[k] ^= 0x20;
        std::fs::write(&p, bytes).unwrap();
    }
    let third = FeMesh::new(&params, &st).unwrap();
    assert!(!third.origin[0].from_cache, "a corrupt file is not trusted");
    assert!(
        FeMesh::new(&params, &st).unwrap().origin[0].from_cache,
        "and it was rewritten"
    );
    // A changed input (material) is a different key: built, not read.
    let mut stiffer = params;
    stiffer.material.youngs_modulus *= 1.1;
    assert!(!FeMesh::new(&stiffer, &st).unwrap().origin[0].from_cache);
}

#[test]
fn loaded_contacts_allocates_nothing_in_steady_use() {
    // The dynamics calls it at every Runge–Kutta stage: after the first call (thread-local
    // scratch, output capacity) no call may touch the heap.
    let model = FeMesh::new(&Params::default(), &coarse()).unwrap();
    let kin = model.kinematics();
    let lag = 50e-6 / kin.pair().gear.base_radius;
    let mut out = Vec::with_capacity(8);
    let d = BearingDeflection {
        pinion_x: 1e-6,
        pinion_y: -2e-6,
        gear_x: 0.5e-6,
        gear_y: 1e-6,
    };
    model
        .loaded_contacts(0.1, kin.rigid_gear_angle(0.1) - lag, &d, &mut out)
        .unwrap();
    let before = allocations();
    let mut loaded = 0;
    for i in 0..200 {
        let gamma_p = -0.5 + 0.005 * i as f64;
        model
            .loaded_contacts(gamma_p, kin.rigid_gear_angle(gamma_p) - lag, &d, &mut out)
            .unwrap();
        loaded += out.iter().filter(|c| c.force > 0.0).count();
    }
    assert_eq!(allocations() - before, 0, "heap allocations in steady use");
    assert!(
        loaded >= 200,
        "every position carries load ({loaded} loaded contacts)"
    );
}

#[test]
fn a_shaft_seat_outside_the_root_circle_or_a_bad_setting_is_reported_not_meshed() {
    let mut params = Params::default();
    params.pinion.shaft_radius = 0.06;
    let e = FeMesh::new(&params, &coarse()).unwrap_err().to_string();
    assert!(e.contains("shaft_radius"), "{e}");
    let bad = ComplianceSettings {
        depth: f64::NAN,
        ..coarse()
    };
    let e = FeMesh::new(&Params::default(), &bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("compliance.depth"), "{e}");
}

#[test]
fn an_entering_tooth_pair_takes_up_load_from_zero_on_its_tip_rounding() {
    // Vedmar's smooth entry: the new pair's force starts at 0 (no jump) where the gear's tip
    // rounding first meets the pinion's flank under load, off the straight line of action.
    // Bisect in Γ_p for the first loaded position of the entering pair (between the single-pair
    // zone at 2.25° and 3.0°, see the mesh cycle), then check its force just after it.
    let model = FeMesh::new(&Params::default(), &coarse()).unwrap();
    let total = 1000.0 / model.kinematics().pair().gear.base_radius;
    let entering = |gamma_p: f64| -> Option<(f64, gearscope::contact::ContactKind)> {
        let p = static_mesh_point(&model, gamma_p, 1000.0).unwrap();
        p.contacts
            .iter()
            .find(|c| c.contact.pinion_tooth != 0 && c.force > 0.0)
            .map(|c| (c.force, c.contact.kind))
    };
    let (mut lo, mut hi) = (2.25f64.to_radians(), 3.0f64.to_radians());
    assert!(entering(lo).is_none() && entering(hi).is_some());
    while hi - lo > 1e-7 {
        let mid = 0.5 * (lo + hi);
        if entering(mid).is_some() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // 1e-7 rad after the onset the pinion has turned 5 nm along the line of action: the new
    // pair can carry at most a few N (mesh stiffness × 5 nm ≈ 2 N); 0.1 % of the load bounds it.
    let (f, kind) = entering(hi).unwrap();
    assert!(f < 1e-3 * total, "force {f} N at the onset of contact");
    assert_eq!(kind, gearscope::contact::ContactKind::GearTipOnPinionFlank);
    // And it grows from there.
    let (f_later, _) = entering(hi + 0.2f64.to_radians()).unwrap();
    assert!(f_later > 100.0 * f.max(1e-9));
}

/// The finite-element model's typed errors (issue 10): each failure names where it happened.
mod fe_errors {
    use super::*;
    use gearscope::error::FeError;
    use gearscope::Error;

    fn fe_error(r: gearscope::Result<impl std::fmt::Debug>) -> FeError {
        match r {
            Err(Error::FiniteElement(e)) => e,
            other => panic!("expected a finite-element error, got {other:?}"),
        }
    }

    #[test]
    fn a_self_intersecting_outline_names_the_crossing_segment() {
        // A bow tie: segment 1 (1,0)→(0,1) crosses segment 3 (1,1)→(0,0). Segments are
        // constrained in order, so segment 3 is the one that finds its crossing.
        let bow_tie = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        let e = fe_error(mesh_polygon(&bow_tie, 0.01, 25.0));
        assert!(
            matches!(e, FeError::SelfIntersecting { segment } if segment == 3),
            "{e:?}"
        );
    }

    #[test]
    fn a_non_finite_vertex_is_named_by_its_index() {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]];
        let e = fe_error(mesh_polygon(&square, 0.01, 25.0));
        assert!(
            matches!(e, FeError::NonFiniteVertex { index: 2, .. }),
            "{e:?}"
        );
    }

    #[test]
    fn a_body_with_every_node_clamped_has_no_free_degrees_of_freedom() {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let pm = mesh_polygon(&square, 0.1, 25.0).unwrap();
        let all: Vec<usize> = (0..pm.mesh.nodes.len()).collect();
        let e = fe_error(FeModel::new(
            pm.mesh,
            &steel(PlaneModel::PlaneStrain),
            0.01,
            &all,
        ));
        assert!(matches!(e, FeError::NoFreeDofs), "{e:?}");
    }

    #[test]
    fn an_unclamped_body_fails_its_factorisation_with_the_faer_error_as_source() {
        // No clamp: K is singular (rigid-body modes), so the Cholesky factorisation must fail,
        // and the error keeps faer's reason as its source.
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let pm = mesh_polygon(&square, 0.1, 25.0).unwrap();
        let r = FeModel::new(pm.mesh, &steel(PlaneModel::PlaneStrain), 0.01, &[]);
        let err = match r {
            Err(e) => e,
            Ok(_) => panic!("a free-floating body factorised"),
        };
        let report = err.report();
        assert!(
            report.starts_with("finite-element model: Cholesky"),
            "{report}"
        );
        let fe = fe_error(Err::<(), _>(err));
        assert!(matches!(fe, FeError::Factorisation { .. }), "{fe:?}");
        assert!(std::error::Error::source(&fe).is_some());
    }
}

#[test]
fn the_fe_mesh_size_estimate_is_within_five_percent_of_the_mesh_built() {
    // The estimate that refuses oversized gears before meshing (compliance::flexibility_table::
    // estimated_elements) against the element count of the paper pinion's production mesh.
    // 5 %: the spread of the fit over z = 26 … 200 (m = 5 and 10 mm), see its docs.
    use gearscope::compliance::flexibility_table::estimated_elements;
    let params = Params::default();
    let settings = no_cache();
    let (profile, built) = paper_pinion(&settings, &params);
    let estimate = estimated_elements(&profile, params.pinion.shaft_radius, &settings).unwrap();
    let actual = built.model.mesh.elements.len();
    common::assert_relative("estimated elements", estimate as f64, actual as f64, 0.05);
}
