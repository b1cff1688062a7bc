//! 2-D linear elasticity with quadratic 6-node triangles (T6), sparse assembly and one sparse
//! Cholesky factorisation (faer) reused for every load case.
//!
//! Element: straight-sided T6, corner nodes 0, 1, 2 counter-clockwise, mid-side nodes 3 = (0,1),
//! 4 = (1,2), 5 = (2,0). Shape functions in area coordinates L_i:
//! N_i = L_i (2 L_i − 1) (corners), N_3 = 4 L_0 L_1, N_4 = 4 L_1 L_2, N_5 = 4 L_2 L_0.
//! The stiffness K_e = t ∫ Bᵀ D B dA is integrated by the 3-point rule at the mid-sides, exact
//! for the quadratic integrand of a straight-sided T6. t is the thickness (the face width L).

use crate::error::FeError;
use crate::params::{MaterialParams, PlaneModel};
use crate::{Error, Result};
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::Side;

/// A mesh of quadratic triangles.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    /// Node coordinates [m].
    pub nodes: Vec<[f64; 2]>,
    /// Elements: corner nodes 0..3 counter-clockwise, then mid-side nodes (0,1), (1,2), (2,0).
    pub elements: Vec<[usize; 6]>,
}

/// Elasticity matrix D (σ = D ε, engineering shear strain) of the plane model [Pa].
pub fn elasticity_matrix(material: &MaterialParams) -> [[f64; 3]; 3] {
    let e = material.youngs_modulus;
    let nu = material.poisson_ratio;
    match material.plane_model {
        PlaneModel::PlaneStrain => {
            let c = e / ((1.0 + nu) * (1.0 - 2.0 * nu));
            [
                [c * (1.0 - nu), c * nu, 0.0],
                [c * nu, c * (1.0 - nu), 0.0],
                [0.0, 0.0, c * (1.0 - 2.0 * nu) / 2.0],
            ]
        }
        PlaneModel::PlaneStress => {
            let c = e / (1.0 - nu * nu);
            [
                [c, c * nu, 0.0],
                [c * nu, c, 0.0],
                [0.0, 0.0, c * (1.0 - nu) / 2.0],
            ]
        }
    }
}

/// Validates E > 0 and 0 ≤ ν < 0.5.
pub fn check_material(material: &MaterialParams) -> Result<()> {
    let e = material.youngs_modulus;
    if !(e.is_finite() && e > 0.0) {
        return Err(Error::out_of_range(
            "material.youngs_modulus",
            e,
            "finite and > 0 Pa",
        ));
    }
    let nu = material.poisson_ratio;
    if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
        return Err(Error::out_of_range(
            "material.poisson_ratio",
            nu,
            "0 ≤ ν < 0.5",
        ));
    }
    Ok(())
}

/// T6 shape functions at area coordinates (l0, l1, l2).
#[inline]
pub fn shape_functions(l: [f64; 3]) -> [f64; 6] {
    [
        l[0] * (2.0 * l[0] - 1.0),
        l[1] * (2.0 * l[1] - 1.0),
        l[2] * (2.0 * l[2] - 1.0),
        4.0 * l[0] * l[1],
        4.0 * l[1] * l[2],
        4.0 * l[2] * l[0],
    ]
}

/// Area coordinates of point `p` in the triangle of corners `c` (straight sides), and twice its
/// signed area.
#[inline]
pub fn area_coordinates(c: [[f64; 2]; 3], p: [f64; 2]) -> ([f64; 3], f64) {
    let a2 = (c[1][0] - c[0][0]) * (c[2][1] - c[0][1]) - (c[2][0] - c[0][0]) * (c[1][1] - c[0][1]);
    let l1 =
        ((c[2][0] - c[0][0]) * (p[1] - c[0][1]) - (c[2][1] - c[0][1]) * (p[0] - c[0][0])) / -a2;
    let l2 = ((c[1][0] - c[0][0]) * (p[1] - c[0][1]) - (c[1][1] - c[0][1]) * (p[0] - c[0][0])) / a2;
    ([1.0 - l1 - l2, l1, l2], a2)
}

/// Element stiffness K_e (12 × 12, dofs ordered u_0, v_0, u_1, v_1, …) of a straight-sided T6.
pub fn element_stiffness(
    xy: &[[f64; 2]; 6],
    d: &[[f64; 3]; 3],
    thickness: f64,
) -> Result<[[f64; 12]; 12]> {
    let (x, y) = (
        [xy[0][0], xy[1][0], xy[2][0]],
        [xy[0][1], xy[1][1], xy[2][1]],
    );
    let a2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if a2.is_nan() || a2 <= 0.0 {
        return Err(FeError::DegenerateElement {
            corners: [xy[0], xy[1], xy[2]],
            twice_area: a2,
        }
        .into());
    }
    // ∂L_i/∂x = b_i / 2A, ∂L_i/∂y = c_i / 2A.
    let b = [y[1] - y[2], y[2] - y[0], y[0] - y[1]];
    let c = [x[2] - x[1], x[0] - x[2], x[1] - x[0]];
    let mut k = [[0.0; 12]; 12];
    let points = [[0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5]];
    let w = thickness * a2 / 2.0 / 3.0;
    for l in points {
        // dN/dL_i
        let dn_dl = |i: usize| -> [f64; 3] {
            match i {
                0 => [4.0 * l[0] - 1.0, 0.0, 0.0],
                1 => [0.0, 4.0 * l[1] - 1.0, 0.0],
                2 => [0.0, 0.0, 4.0 * l[2] - 1.0],
                3 => [4.0 * l[1], 4.0 * l[0], 0.0],
                4 => [0.0, 4.0 * l[2], 4.0 * l[1]],
                _ => [4.0 * l[2], 0.0, 4.0 * l[0]],
            }
        };
        let mut bm = [[0.0; 12]; 3];
        for a in 0..6 {
            let g = dn_dl(a);
            let dx = (g[0] * b[0] + g[1] * b[1] + g[2] * b[2]) / a2;
            let dy = (g[0] * c[0] + g[1] * c[1] + g[2] * c[2]) / a2;
            bm[0][2 * a] = dx;
            bm[1][2 * a + 1] = dy;
            bm[2][2 * a] = dy;
            bm[2][2 * a + 1] = dx;
        }
        // DB
        let mut db = [[0.0; 12]; 3];
        for r in 0..3 {
            for j in 0..12 {
                db[r][j] = d[r][0] * bm[0][j] + d[r][1] * bm[1][j] + d[r][2] * bm[2][j];
            }
        }
        for i in 0..12 {
            for j in 0..12 {
                k[i][j] += w * (bm[0][i] * db[0][j] + bm[1][i] * db[1][j] + bm[2][i] * db[2][j]);
            }
        }
    }
    Ok(k)
}

/// A point inside the mesh located in its element: the element's six node indices and the shape
/// function values there. Evaluates or applies a vector at that point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshPoint {
    pub nodes: [usize; 6],
    pub weights: [f64; 6],
}

impl Mesh {
    /// Locates `p` in the mesh (brute force over elements with a small tolerance for points on
    /// an edge). Returns `None` outside.
    pub fn locate(&self, p: [f64; 2]) -> Option<MeshPoint> {
        let mut best: Option<(f64, MeshPoint)> = None;
        for e in &self.elements {
            let c = [self.nodes[e[0]], self.nodes[e[1]], self.nodes[e[2]]];
            let (l, _) = area_coordinates(c, p);
            let min = l[0].min(l[1]).min(l[2]);
            if min >= -1e-9 {
                return Some(MeshPoint {
                    nodes: *e,
                    weights: shape_functions(l),
                });
            }
            if min > -1e-3 && best.as_ref().is_none_or(|(m, _)| min > *m) {
                let lc = [l[0].max(0.0), l[1].max(0.0), l[2].max(0.0)];
                let s = lc[0] + lc[1] + lc[2];
                let lc = [lc[0] / s, lc[1] / s, lc[2] / s];
                best = Some((
                    min,
                    MeshPoint {
                        nodes: *e,
                        weights: shape_functions(lc),
                    },
                ));
            }
        }
        // A point a hair outside (round-off on a curved boundary) snaps to the nearest element.
        best.map(|(_, mp)| mp)
    }
}

/// The assembled and factorised model: K u = f with the clamped dofs eliminated.
pub struct FeModel {
    pub mesh: Mesh,
    /// Global dof (2·node + component) → free dof index, or `usize::MAX` when clamped.
    free_index: Vec<usize>,
    n_free: usize,
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
}

impl std::fmt::Debug for FeModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FeModel")
            .field("nodes", &self.mesh.nodes.len())
            .field("elements", &self.mesh.elements.len())
            .field("free_dofs", &self.n_free)
            .finish()
    }
}

impl FeModel {
    /// Assembles K for `mesh` (thickness `thickness` [m]) with the nodes in `clamped` fixed in
    /// both directions, and factorises it (sparse LLᵀ).
    pub fn new(
        mesh: Mesh,
        material: &MaterialParams,
        thickness: f64,
        clamped: &[usize],
    ) -> Result<Self> {
        let fixed: Vec<(usize, usize)> = clamped.iter().flat_map(|&n| [(n, 0), (n, 1)]).collect();
        Self::with_fixed_dofs(mesh, material, thickness, &fixed)
    }

    /// As [`FeModel::new`] with single fixed dofs `(node, component)` (component 0 = x, 1 = y).
    pub fn with_fixed_dofs(
        mesh: Mesh,
        material: &MaterialParams,
        thickness: f64,
        fixed: &[(usize, usize)],
    ) -> Result<Self> {
        check_material(material)?;
        if !(thickness.is_finite() && thickness > 0.0) {
            return Err(Error::out_of_range(
                "thickness",
                thickness,
                "finite and > 0 m",
            ));
        }
        let d = elasticity_matrix(material);
        let n_dof = 2 * mesh.nodes.len();
        let mut free_index = vec![0usize; n_dof];
        for &(n, c) in fixed {
            if n >= mesh.nodes.len() || c > 1 {
                return Err(FeError::ClampedDofOutOfRange {
                    node: n,
                    component: c,
                    nodes: mesh.nodes.len(),
                }
                .into());
            }
            free_index[2 * n + c] = usize::MAX;
        }
        let mut n_free = 0;
        for f in free_index.iter_mut() {
            if *f == 0 {
                *f = n_free;
                n_free += 1;
            }
        }
        if n_free == 0 {
            return Err(FeError::NoFreeDofs.into());
        }
        let mut triplets = Vec::with_capacity(mesh.elements.len() * 78);
        for e in &mesh.elements {
            let xy = e.map(|n| mesh.nodes[n]);
            let ke = element_stiffness(&xy, &d, thickness)?;
            let dofs: [usize; 12] = std::array::from_fn(|i| free_index[2 * e[i / 2] + i % 2]);
            for i in 0..12 {
                let gi = dofs[i];
                if gi == usize::MAX {
                    continue;
                }
                for j in 0..12 {
                    let gj = dofs[j];
                    // Lower triangle only: the factorisation reads Side::Lower.
                    if gj == usize::MAX || gj > gi {
                        continue;
                    }
                    triplets.push(Triplet::new(gi, gj, ke[i][j]));
                }
            }
        }
        let k = SparseColMat::<usize, f64>::try_new_from_triplets(n_free, n_free, &triplets)
            .map_err(|e| FeError::Assembly {
                dofs: n_free,
                reason: format!("{e:?}"),
            })?;
        let llt = k
            .sp_cholesky(Side::Lower)
            .map_err(|source| FeError::Factorisation {
                dofs: n_free,
                source,
            })?;
        Ok(Self {
            mesh,
            free_index,
            n_free,
            llt,
        })
    }

    /// Number of free degrees of freedom.
    pub fn free_dofs(&self) -> usize {
        self.n_free
    }

    /// A zero load matrix with `cases` columns.
    pub fn zero_loads(&self, cases: usize) -> faer::Mat<f64> {
        faer::Mat::zeros(self.n_free, cases)
    }

    /// Adds the force `force` [N] at node `node` to column `case` of `loads`.
    pub fn add_nodal_force(
        &self,
        loads: &mut faer::Mat<f64>,
        case: usize,
        node: usize,
        force: [f64; 2],
    ) {
        for (c, f) in force.iter().enumerate() {
            let i = self.free_index[2 * node + c];
            if i != usize::MAX {
                loads[(i, case)] += f;
            }
        }
    }

    /// Adds a point force at an interior point (consistent nodal loads N_a · F).
    pub fn add_point_force(
        &self,
        loads: &mut faer::Mat<f64>,
        case: usize,
        at: &MeshPoint,
        force: [f64; 2],
    ) {
        for a in 0..6 {
            let w = at.weights[a];
            self.add_nodal_force(loads, case, at.nodes[a], [w * force[0], w * force[1]]);
        }
    }

    /// Solves K u = f in place for every column.
    pub fn solve_in_place(&self, loads: &mut faer::Mat<f64>) {
        self.llt.solve_in_place(loads.as_mut());
    }

    /// Displacement of node `node` in solution column `case`.
    pub fn nodal_displacement(&self, u: &faer::Mat<f64>, case: usize, node: usize) -> [f64; 2] {
        let g = |c: usize| {
            let i = self.free_index[2 * node + c];
            if i == usize::MAX {
                0.0
            } else {
                u[(i, case)]
            }
        };
        [g(0), g(1)]
    }

    /// Displacement at a located point in solution column `case`.
    pub fn displacement_at(&self, u: &faer::Mat<f64>, case: usize, at: &MeshPoint) -> [f64; 2] {
        let mut d = [0.0; 2];
        for a in 0..6 {
            let n = self.nodal_displacement(u, case, at.nodes[a]);
            d[0] += at.weights[a] * n[0];
            d[1] += at.weights[a] * n[1];
        }
        d
    }
}
