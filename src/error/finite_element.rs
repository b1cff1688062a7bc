//! What can go wrong in the finite-element model, each case with the place it happened.

use thiserror::Error;

/// A failure of the finite-element model: meshing (spade), assembly and factorisation (faer),
/// the load cases, the flexibility table, or the contact-force solve of eqs 30–31.
#[derive(Debug, Error)]
pub enum FeError {
    /// The gears' meshes would not fit the memory budget: refused before meshing.
    #[error(
        "the finite-element meshes would have about {estimated_elements} elements, more than the \
         {limit} that fit the memory budget of {budget_gb} GB ({what}); gears this large are far \
         from the paper's: use the linear stand-in model (`--model linear` of static, run, sweep …) or smaller gears"
    )]
    MeshTooLarge {
        estimated_elements: usize,
        limit: usize,
        budget_gb: f64,
        what: String,
    },
    /// A boundary loop with fewer than three vertices.
    #[error("a boundary loop with {vertices} vertices cannot be meshed")]
    TooFewVertices { vertices: usize },
    /// A boundary vertex with a NaN or infinite coordinate.
    #[error("boundary vertex {index} is not finite ({x} m, {y} m)")]
    NonFiniteVertex { index: usize, x: f64, y: f64 },
    /// The triangulation refused a boundary vertex.
    #[error("inserting boundary vertex ({x} m, {y} m) into the triangulation")]
    VertexInsertion {
        x: f64,
        y: f64,
        #[source]
        source: spade::InsertionError,
    },
    /// Two consecutive boundary vertices at the same place.
    #[error("boundary vertices {first} and {second} coincide")]
    CoincidentVertices { first: usize, second: usize },
    /// A boundary segment that crosses another one.
    #[error("boundary segment {segment} crosses another one (self-intersecting outline)")]
    SelfIntersecting { segment: usize },
    /// Quality refinement ran out of its vertex budget.
    #[error(
        "mesh refinement did not complete: its budget of {budget} added vertices is exhausted"
    )]
    RefinementIncomplete { budget: usize },
    /// The triangulation has no element inside the outline.
    #[error("meshing produced no elements")]
    NoElements,
    /// A boundary segment that did not become an element edge.
    #[error("boundary segment {segment} is not an element edge")]
    BoundaryNotAnEdge { segment: usize },
    /// The gear body's mesh came back without one of its boundary loops (outline, shaft seat).
    #[error("meshing lost a boundary loop: {expected} loops expected, {found} returned")]
    LostBoundaryLoop { expected: usize, found: usize },
    /// An element whose corners are not counter-clockwise or coincide.
    #[error("element with corners {corners:?} m has non-positive area (2A = {twice_area:e} m²)")]
    DegenerateElement {
        corners: [[f64; 2]; 3],
        twice_area: f64,
    },
    /// A clamped degree of freedom that names no node of the mesh.
    #[error("clamped degree of freedom (node {node}, component {component}) is not in the mesh of {nodes} nodes")]
    ClampedDofOutOfRange {
        node: usize,
        component: usize,
        nodes: usize,
    },
    /// Every degree of freedom is clamped.
    #[error("no free degrees of freedom: the whole body is clamped")]
    NoFreeDofs,
    /// faer refused the stiffness matrix's triplets.
    #[error("sparse assembly of K ({dofs} free dofs): {reason}")]
    Assembly { dofs: usize, reason: String },
    /// The sparse Cholesky factorisation of K failed (K is not positive definite: the body is
    /// not clamped, or an element is degenerate).
    #[error("Cholesky factorisation of K ({dofs} free dofs) failed (is the body clamped?)")]
    Factorisation {
        dofs: usize,
        #[source]
        source: faer::sparse::linalg::LltError,
    },
    /// A load case whose displacement has a NaN or infinite entry.
    #[error("non-finite displacement in load case {load_case} (load at s = {s_m} m)")]
    NonFiniteDisplacement { load_case: usize, s_m: f64 },
    /// A flexibility evaluation point that lies outside the meshed body: the depth h below the
    /// flank at flank coordinate s, on the tooth Δ teeth from the loaded one.
    #[error("evaluation point at depth {depth_m} m below s = {s_m} m on tooth Δ = {delta} is outside the mesh")]
    OutsideMesh { delta: i32, s_m: f64, depth_m: f64 },
    /// Fewer table rows than the five tooth offsets Δ = −2…2.
    #[error("the flexibility table has {found} of its 5 tooth-offset rows")]
    MissingRows { found: usize },
    /// The flexibility matrix of the contacts of eqs 30–31 is singular.
    #[error(
        "singular flexibility matrix in the contact-force solve of eqs 30–31 (column {column})"
    )]
    SingularFlexibility { column: usize },
    /// The table could not be serialised for the cache.
    #[error("serialising the flexibility table for the cache")]
    Serialise {
        #[source]
        source: serde_json::Error,
    },
}
