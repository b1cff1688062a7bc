//! Meshing of a polygonal region into quadratic triangles: constrained Delaunay triangulation
//! with quality refinement (spade), then mid-side nodes.
//!
//! Every polygon vertex stays a mesh vertex (`keep_constraint_edges`), so load positions placed
//! as boundary vertices are nodes. Grading comes from the boundary: short boundary segments (on
//! the loaded flank) force small triangles nearby, and the angle limit grows them smoothly into
//! the body up to `max_area`.

use super::fe::Mesh;
use crate::error::FeError;
use crate::Result;
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};
use std::collections::HashMap;

/// The most vertices quality refinement may add to one region (about 2 GB of T6 model).
pub const MAX_ADDED_VERTICES: usize = 2_000_000;

/// A meshed polygon: the T6 mesh and, for each polygon vertex, its node index.
#[derive(Debug, Clone)]
pub struct PolygonMesh {
    pub mesh: Mesh,
    pub boundary_nodes: Vec<usize>,
    /// For each boundary segment i (vertex i to vertex i+1), its mid-side node.
    pub boundary_mid_nodes: Vec<usize>,
}

/// Meshes the closed simple polygon `polygon` (counter-clockwise, last point ≠ first) with
/// quality triangles (smallest angle ≥ `min_angle_deg`) of area ≤ `max_area` [m²].
pub fn mesh_polygon(
    polygon: &[[f64; 2]],
    max_area: f64,
    min_angle_deg: f64,
) -> Result<PolygonMesh> {
    let mut m = mesh_region(&[polygon], max_area, min_angle_deg)?;
    m.pop()
        .ok_or(FeError::LostBoundaryLoop {
            expected: 1,
            found: 0,
        })
        .map_err(Into::into)
}

/// Meshes the region bounded by closed loops (an outer boundary and holes; a point is inside
/// when its winding number is odd). Returns one [`PolygonMesh`] per loop with that loop's
/// boundary nodes; the mesh itself is in the first one (the others hold an empty mesh).
pub fn mesh_region(
    loops: &[&[[f64; 2]]],
    max_area: f64,
    min_angle_deg: f64,
) -> Result<Vec<PolygonMesh>> {
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
    let mut all_handles = Vec::with_capacity(loops.len());
    for polygon in loops {
        if polygon.len() < 3 {
            return Err(FeError::TooFewVertices {
                vertices: polygon.len(),
            }
            .into());
        }
        if let Some((index, p)) = polygon
            .iter()
            .enumerate()
            .find(|(_, p)| !(p[0].is_finite() && p[1].is_finite()))
        {
            let [x, y] = *p;
            return Err(FeError::NonFiniteVertex { index, x, y }.into());
        }
        let mut handles = Vec::with_capacity(polygon.len());
        for p in polygon.iter() {
            let h =
                cdt.insert(Point2::new(p[0], p[1]))
                    .map_err(|source| FeError::VertexInsertion {
                        x: p[0],
                        y: p[1],
                        source,
                    })?;
            handles.push(h);
        }
        all_handles.push(handles);
    }
    for handles in &all_handles {
        for i in 0..handles.len() {
            let (a, b) = (handles[i], handles[(i + 1) % handles.len()]);
            if a == b {
                return Err(FeError::CoincidentVertices {
                    first: i,
                    second: (i + 1) % handles.len(),
                }
                .into());
            }
            if !cdt.can_add_constraint(a, b) {
                return Err(FeError::SelfIntersecting { segment: i }.into());
            }
            cdt.add_constraint(a, b);
        }
    }
    let result = cdt.refine(
        RefinementParameters::<f64>::new()
            .exclude_outer_faces(true)
            .keep_constraint_edges()
            .with_max_allowed_area(max_area)
            .with_angle_limit(AngleLimit::from_deg(min_angle_deg))
            .with_max_additional_vertices(MAX_ADDED_VERTICES),
    );
    if !result.refinement_complete {
        return Err(FeError::RefinementIncomplete {
            budget: MAX_ADDED_VERTICES,
        }
        .into());
    }
    let excluded: std::collections::HashSet<_> = result.excluded_faces.iter().copied().collect();
    let mut nodes: Vec<[f64; 2]> = vec![[0.0; 2]; cdt.num_vertices()];
    for v in cdt.vertices() {
        let p = v.position();
        nodes[v.fix().index()] = [p.x, p.y];
    }
    let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
    let mut elements = Vec::new();
    for f in cdt.inner_faces() {
        if excluded.contains(&f.fix()) {
            continue;
        }
        let v = f.vertices().map(|v| v.fix().index());
        let mut c = [v[0], v[1], v[2]];
        let (a, b, d) = (nodes[c[0]], nodes[c[1]], nodes[c[2]]);
        let a2 = (b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]);
        if a2 < 0.0 {
            c.swap(1, 2);
        }
        let mut m = [0usize; 3];
        for (k, (i, j)) in [(c[0], c[1]), (c[1], c[2]), (c[2], c[0])]
            .into_iter()
            .enumerate()
        {
            let key = (i.min(j), i.max(j));
            m[k] = *mid.entry(key).or_insert_with(|| {
                let (p, q) = (nodes[i], nodes[j]);
                nodes.push([(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0]);
                nodes.len() - 1
            });
        }
        elements.push([c[0], c[1], c[2], m[0], m[1], m[2]]);
    }
    if elements.is_empty() {
        return Err(FeError::NoElements.into());
    }
    let mesh = Mesh { nodes, elements };
    let mut out = Vec::with_capacity(all_handles.len());
    for handles in &all_handles {
        let boundary_nodes: Vec<usize> = handles.iter().map(|h| h.index()).collect();
        let mut boundary_mid_nodes = Vec::with_capacity(boundary_nodes.len());
        for i in 0..boundary_nodes.len() {
            let (a, b) = (
                boundary_nodes[i],
                boundary_nodes[(i + 1) % boundary_nodes.len()],
            );
            let m = mid
                .get(&(a.min(b), a.max(b)))
                .copied()
                .ok_or(FeError::BoundaryNotAnEdge { segment: i })?;
            boundary_mid_nodes.push(m);
        }
        out.push(PolygonMesh {
            mesh: Mesh::default(),
            boundary_nodes,
            boundary_mid_nodes,
        });
    }
    if let Some(first) = out.first_mut() {
        first.mesh = mesh;
    }
    Ok(out)
}
