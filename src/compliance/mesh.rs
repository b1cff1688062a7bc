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
use spade::handles::{FixedFaceHandle, FixedVertexHandle, InnerTag};
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};
use std::collections::{HashMap, HashSet};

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
    let mut cdt = Cdt::new();
    let all_handles = insert_loops(&mut cdt, loops)?;
    constrain_loops(&mut cdt, &all_handles)?;
    let excluded = refine(&mut cdt, max_area, min_angle_deg)?;
    let (mesh, mid) = quadratic_mesh(&cdt, &excluded)?;
    loop_meshes(&all_handles, &mid, mesh)
}

/// The triangulation [`mesh_region`] refines.
type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// Mid-side node of each mesh edge (its end nodes, smaller first).
type MidNodes = HashMap<(usize, usize), usize>;

/// Every loop's vertices inserted into `cdt`, with their handles (loop by loop); an error for
/// a loop of fewer than three vertices or a non-finite vertex.
fn insert_loops(cdt: &mut Cdt, loops: &[&[[f64; 2]]]) -> Result<Vec<Vec<FixedVertexHandle>>> {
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
    Ok(all_handles)
}

/// Each loop's segments added as constraint edges; an error for coincident vertices or
/// segments that cross.
fn constrain_loops(cdt: &mut Cdt, all_handles: &[Vec<FixedVertexHandle>]) -> Result<()> {
    for handles in all_handles {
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
    Ok(())
}

/// Quality refinement to triangles of area ≤ `max_area` and smallest angle ≥ `min_angle_deg`
/// (constraint edges kept, at most [`MAX_ADDED_VERTICES`] added); returns the faces outside
/// the region.
fn refine(
    cdt: &mut Cdt,
    max_area: f64,
    min_angle_deg: f64,
) -> Result<HashSet<FixedFaceHandle<InnerTag>>> {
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
    Ok(result.excluded_faces.iter().copied().collect())
}

/// The T6 mesh of the region's triangles (those not `excluded`), each counter-clockwise, with
/// a mid-side node on each edge; an error where no triangle is left.
fn quadratic_mesh(
    cdt: &Cdt,
    excluded: &HashSet<FixedFaceHandle<InnerTag>>,
) -> Result<(Mesh, MidNodes)> {
    let mut nodes: Vec<[f64; 2]> = vec![[0.0; 2]; cdt.num_vertices()];
    for v in cdt.vertices() {
        let p = v.position();
        nodes[v.fix().index()] = [p.x, p.y];
    }
    let mut mid: MidNodes = HashMap::new();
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
    Ok((Mesh { nodes, elements }, mid))
}

/// One [`PolygonMesh`] per loop with its boundary nodes and mid-side nodes, `mesh` in the
/// first; an error where a loop segment is not a mesh edge.
fn loop_meshes(
    all_handles: &[Vec<FixedVertexHandle>],
    mid: &MidNodes,
    mesh: Mesh,
) -> Result<Vec<PolygonMesh>> {
    let mut out = Vec::with_capacity(all_handles.len());
    for handles in all_handles {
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
