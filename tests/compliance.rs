//! Checks of the compliance module against independent numbers: the FE core against exact
//! linear fields (patch test) and beam theory, the Hertz term against quadrature of the Hertz
//! stresses, the force solve against its own residual and complementarity conditions.

use gearscope::compliance::fe::{FeModel, Mesh};
use gearscope::compliance::hertz::{compression, half_width, HertzMaterial};
use gearscope::compliance::mesh::{mesh_polygon, PolygonMesh};
use gearscope::compliance::solve::{
    solve_contact_forces, ForceSolveSettings, NearContactLaw, MAX_CONTACTS,
};
use gearscope::params::{MaterialParams, PlaneModel};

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
        assert!(model.mesh.elements.len() > 50, "mesh is irregular and not trivial");
        assert!(worst < 1e-9, "{plane:?}: worst relative nodal error {worst:e}");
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
    assert!(rel < 0.01, "FE {v:e} m vs Timoshenko {reference:e} m ({rel:e})");
}

#[test]
fn hertz_compression_equals_quadrature_of_the_hertz_axis_strains() {
    // Independent route: integrate ε_z(z) = [(1−ν²)σ_z − ν(1+ν)σ_x]/E from 0 to h with the Hertz
    // axis stresses of Johnson (Contact Mechanics, eq 4.49), composite Gauss–Legendre in asinh-
    // stretched z (σ varies on the scale b ≪ h). 400 × 5 nodes resolve it to ~1e-12.
    let material = steel(PlaneModel::PlaneStrain);
    let hm = HertzMaterial::new(&material);
    let (face, radius) = (0.025, 8.5e-3);
    for (force, depth) in [(21_000.0, 0.5e-3), (500.0, 0.5e-3), (21_000.0, 2e-3), (5.0, 0.1e-3)] {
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
            let (w0, w1) = (w_max * k as f64 / m as f64, w_max * (k + 1) as f64 / m as f64);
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
        assert!((du - fd).abs() < 1e-6 * fd, "du/d_force {du:e} vs difference {fd:e}");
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
            assert!(s - overlap[i] >= -1e-9 * overlap[i].abs(), "unloaded contact {i} penetrates");
        }
    }
}

#[test]
fn one_contact_force_satisfies_eq_30_to_1e_9() {
    let mut flex = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    flex[0][0] = 3.0e-9; // m/N, of the order of a tooth pair
    let mut f = [0.0; 1];
    for delta in [1e-8, 1e-6, 7e-5] {
        solve_contact_forces(&[delta], &flex, &[law()], &ForceSolveSettings::default(), &mut f)
            .unwrap();
        residual_check(&[delta], &flex, &f);
        assert!(f[0] > 0.0);
    }
}

#[test]
fn three_contacts_share_the_load_and_an_overlapped_but_shielded_one_carries_none() {
    // Coupled flexibilities (symmetric, diagonally dominant as neighbour teeth give them).
    let mut flex = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    let a = [[3.0e-9, 0.8e-9, 0.1e-9], [0.8e-9, 2.5e-9, 0.9e-9], [0.1e-9, 0.9e-9, 3.2e-9]];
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

#[allow(dead_code)]
fn _mesh_type_is_public(_: Mesh) {}

#[test]
#[ignore = "exploration"]
fn explore_paper_pinion_table() {
    use gearscope::compliance::table::build_table;
    use gearscope::compliance::ComplianceSettings;
    use gearscope::geometry::{GearPair, ToothProfile};
    let params = gearscope::Params::default();
    let pair = GearPair::new(&params);
    let profile = ToothProfile::new(&pair.pinion).unwrap();
    let st = ComplianceSettings::default();
    let t0 = std::time::Instant::now();
    let b = build_table(&profile, &params.material, 0.025, 0.02, &st).unwrap();
    println!("build {:?} nodes {} elems {} dofs {}", t0.elapsed(), b.table.nodes, b.table.elements, b.table.free_dofs);
    let n = b.table.grid.len();
    for (i, s) in b.table.grid.positions().iter().enumerate() {
        println!("s {:.3} mm diag {:.4e} +1 {:.4e} -1 {:.4e} +2 {:.3e}", s*1e3, b.table.loaded_tooth[i*n+i], b.table.neighbours[2][i*n+i], b.table.neighbours[1][i*n+i], b.table.neighbours[3][i*n+i]);
    }
}

#[test]
#[ignore = "exploration"]
fn explore_mesh_cycle() {
    use gearscope::compliance::stiffness::*;
    use gearscope::compliance::{ComplianceSettings, FeMesh};
    let params = gearscope::Params::default();
    let mut st = ComplianceSettings::default();
    st.use_cache = false;
    let t0 = std::time::Instant::now();
    let m = FeMesh::new(&params, &st).unwrap();
    println!("build {:?}", t0.elapsed());
    let pts = mesh_cycle(&m, 1000.0, 24).unwrap();
    for p in &pts {
        println!("Γp {:7.3}° te {:.3} µm F {:8.1} k {:.4e} contacts {:?}", p.pinion_angle.to_degrees(), p.transmission_error*1e6, p.total_force, p.mesh_stiffness,
          p.contacts.iter().map(|c| (c.contact.pinion_tooth, c.contact.kind.name(), (c.force*10.0).round()/10.0, (c.contact.overlap*1e9).round()/1e3)).collect::<Vec<_>>());
    }
    println!("summary {:?}", stiffness_summary(&pts));
    println!("iso {:?}", iso6336_stiffness(m.kinematics().pair(), 1.25));
}

#[test]
#[ignore = "exploration"]
fn explore_convergence() {
    use gearscope::compliance::hertz::*;
    use gearscope::compliance::table::build_table;
    use gearscope::compliance::ComplianceSettings;
    use gearscope::geometry::{GearPair, ToothProfile};
    let params = gearscope::Params::default();
    let pair = GearPair::new(&params);
    let profile = ToothProfile::new(&pair.pinion).unwrap();
    let s_pitch = {
        let rho = pair.pinion.base_radius * pair.working_pressure_angle.tan();
        rho * rho / (2.0 * pair.pinion.base_radius)
    };
    let rho = pair.pinion.base_radius * pair.working_pressure_angle.tan();
    let f = 21283.6;
    let hm = HertzMaterial::new(&params.material);
    for (seg, area, depth, plane) in [(0.2e-3, 4e-6, 0.5e-3, 0), (0.1e-3, 2e-6, 0.5e-3, 0), (0.05e-3, 1e-6, 0.5e-3, 0), (0.1e-3, 2e-6, 0.3e-3, 0), (0.1e-3, 2e-6, 0.8e-3, 0), (0.1e-3, 2e-6, 0.5e-3, 1)] {
        let mut st = ComplianceSettings::default();
        st.flank_segment = seg;
        st.max_element_area = area;
        st.depth = depth;
        let mut mat = params.material;
        if plane == 1 { mat.plane_model = gearscope::params::PlaneModel::PlaneStress; }
        let hm = if plane == 1 { HertzMaterial::new(&mat) } else { hm };
        let t0 = std::time::Instant::now();
        let b = build_table(&profile, &mat, 0.025, 0.02, &st).unwrap();
        let a = b.table.self_flexibility(s_pitch);
        let r = effective_radius(rho, rho);
        let u = compression(f, depth, r, &hm, 0.025).0;
        let total = 2.0 * (a + u / f);
        println!("seg {seg:e} area {area:e} h {depth:e} plane {plane}: α {a:.5e} u_c/F {:.4e} pair compliance {total:.5e} -> k {:.4e}  ({:?}, {} dofs)", u / f, 1.0 / total, t0.elapsed(), b.table.free_dofs);
    }
}
