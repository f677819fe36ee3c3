//! The triangulated mesh of world features (thesis §4.2, Fig 4.1), kept by `spade`.
//!
//! Features are inserted one at a time. The thesis (§4.2, Fig 4.1) finds the triangle that
//! holds the new feature and connects the feature to that triangle's three corners; spade does
//! that and then restores the Delaunay property by flipping edges, which the thesis does not.
//! Deviation: the flips keep the mesh free of the long thin triangles plain insertion builds
//! up, and the diagonal test below re-decides every quadrilateral by Co anyway, so where the
//! two meshes differ the test keeps the more likely obstacle. Every mesh edge is a
//! construction line. The diagonal
//! test of §4.2.2 can prefer the non-Delaunay diagonal of a quadrilateral; spade has no public
//! edge flip, so a preferred diagonal is kept as a constraint edge of the constrained
//! triangulation (CRATES.md).

use super::feature::FeatureId;
use spade::handles::{FixedUndirectedEdgeHandle, FixedVertexHandle};
use spade::{
    ConstrainedDelaunayTriangulation, HasPosition, Point2, PositionInTriangulation, Triangulation,
};
use std::collections::{BTreeMap, BTreeSet};
use vantage_geometry::Vec2;

#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
struct MeshVertex {
    position: Point2<f64>,
    id: FeatureId,
}

impl HasPosition for MeshVertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
}

/// Why a point could not enter the mesh.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// Spade rejected the coordinates (non-finite or beyond its range).
    #[error("feature {0} at ({1}, {2}) cannot be triangulated: coordinates out of range")]
    OutOfRange(FeatureId, f64, f64),
    /// Another vertex already has exactly this position.
    #[error("feature {0} coincides with feature {1}")]
    Duplicate(FeatureId, FeatureId),
}

/// A quadrilateral formed by the two triangles on either side of an edge `a–b`, whose other
/// corners are `c` and `d` (Fig 4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quad {
    /// Edge end.
    pub a: FeatureId,
    /// Edge end.
    pub b: FeatureId,
    /// Opposite corner on one side.
    pub c: FeatureId,
    /// Opposite corner on the other side.
    pub d: FeatureId,
}

/// The mesh: a constrained Delaunay triangulation whose vertices are feature ids.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Mesh {
    cdt: ConstrainedDelaunayTriangulation<MeshVertex>,
    handles: Vec<Option<FixedVertexHandle>>,
}

/// An undirected edge as an ordered pair of feature ids (smaller first).
pub fn edge_key(a: FeatureId, b: FeatureId) -> (FeatureId, FeatureId) {
    if a < b { (a, b) } else { (b, a) }
}

impl Mesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.cdt.num_vertices()
    }

    /// True when the mesh has no vertices.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Inserts feature `id` at `position`.
    pub fn insert(&mut self, id: FeatureId, position: Vec2) -> Result<(), MeshError> {
        if !position.is_finite() || position.abs().max_element() > Self::MAX_COORDINATE_M {
            return Err(MeshError::OutOfRange(id, position.x, position.y));
        }
        // spade refuses non-zero coordinates smaller than about 1e-43 (its exact predicates
        // would underflow); a feature a femtometre from an axis is on it (found by the
        // `world_map` fuzz target: a subnormal coordinate left a feature out of the mesh).
        let snap = |v: f64| {
            if v.abs() < Self::MIN_COORDINATE_M {
                0.0
            } else {
                v
            }
        };
        let before = self.cdt.num_vertices();
        let handle = self
            .cdt
            .insert(MeshVertex {
                position: Point2::new(snap(position.x), snap(position.y)),
                id,
            })
            .map_err(|_| MeshError::OutOfRange(id, position.x, position.y))?;
        if self.cdt.num_vertices() == before {
            // spade replaced an existing vertex with the same position: put the old one back.
            let replaced = self
                .handles
                .iter()
                .position(|h| *h == Some(handle))
                .map(|i| i as FeatureId);
            if let Some(old) = replaced {
                self.cdt.vertex_data_mut(handle).id = old;
                return Err(MeshError::Duplicate(id, old));
            }
        }
        let idx = id as usize;
        if self.handles.len() <= idx {
            self.handles.resize(idx + 1, None);
        }
        self.handles[idx] = Some(handle);
        Ok(())
    }

    /// Moves feature `id` to `position` (remove and re-insert; constraints at it are dropped).
    ///
    /// When the new position cannot be triangulated (out of range, or exactly on another
    /// vertex) the vertex goes back where it was and the error is returned, so a failed move
    /// never drops a feature from the mesh (found by the `world_map` fuzz target).
    pub fn move_vertex(&mut self, id: FeatureId, position: Vec2) -> Result<(), MeshError> {
        let old = self.handle(id).map(|h| self.cdt.vertex(h).position());
        self.remove(id);
        let result = self.insert(id, position);
        if result.is_err()
            && let Some(old) = old
        {
            let _ = self.insert(id, Vec2::new(old.x, old.y));
        }
        result
    }

    /// Coordinates smaller in magnitude than this are stored as 0, metres (see
    /// [`Mesh::insert`]).
    pub const MIN_COORDINATE_M: f64 = 1e-30;

    /// Largest coordinate magnitude the mesh accepts, metres (spade's exact predicates need
    /// coordinates far inside the range of `f64`; no map is a million kilometres wide).
    pub const MAX_COORDINATE_M: f64 = 1e9;

    fn remove(&mut self, id: FeatureId) {
        let Some(handle) = self.handles.get(id as usize).copied().flatten() else {
            return;
        };
        self.cdt.remove(handle);
        self.handles[id as usize] = None;
        // spade moves the last vertex into the freed slot: repair its handle.
        if handle.index() < self.cdt.num_vertices() {
            let moved = self.cdt.vertex(handle).data().id;
            self.handles[moved as usize] = Some(handle);
        }
    }

    /// Every edge as a sorted pair of feature ids, in a deterministic order.
    pub fn edges(&self) -> Vec<(FeatureId, FeatureId)> {
        let mut out: Vec<_> = self
            .cdt
            .undirected_edges()
            .map(|e| {
                let [a, b] = e.vertices();
                edge_key(a.data().id, b.data().id)
            })
            .collect();
        out.sort_unstable();
        out
    }

    /// True when feature `id` is a vertex of the mesh.
    pub fn contains(&self, id: FeatureId) -> bool {
        self.handle(id).is_some_and(|h| {
            h.index() < self.cdt.num_vertices() && self.cdt.vertex(h).data().id == id
        })
    }

    /// True when `a–b` is an edge of the mesh.
    pub fn has_edge(&self, a: FeatureId, b: FeatureId) -> bool {
        self.undirected(a, b).is_some()
    }

    fn handle(&self, id: FeatureId) -> Option<FixedVertexHandle> {
        self.handles.get(id as usize).copied().flatten()
    }

    /// The handle of `id` when it is a vertex of the mesh.
    fn live_handle(&self, id: FeatureId) -> Option<FixedVertexHandle> {
        self.handle(id)
            .filter(|h| h.index() < self.cdt.num_vertices() && self.cdt.vertex(*h).data().id == id)
    }

    fn undirected(&self, a: FeatureId, b: FeatureId) -> Option<FixedUndirectedEdgeHandle> {
        let (ha, hb) = (self.handle(a)?, self.handle(b)?);
        self.cdt
            .get_edge_from_neighbors(ha, hb)
            .map(|e| e.fix().as_undirected())
    }

    /// Every inner edge with a triangle on both sides, as its quadrilateral, deterministic order.
    pub fn quads(&self) -> Vec<Quad> {
        let mut out: Vec<Quad> = self
            .cdt
            .undirected_edges()
            .filter_map(|e| quad_of(e.as_directed()))
            .collect();
        out.sort_unstable_by_key(|q| (q.a, q.b));
        out
    }

    /// The quadrilaterals of [`Mesh::quads`] that have a corner in `ids` (as an end of their
    /// edge or as an opposite corner), in the same order.
    pub fn quads_touching(&self, ids: &BTreeSet<FeatureId>) -> Vec<Quad> {
        let mut out = BTreeMap::new();
        for &id in ids {
            let Some(h) = self.live_handle(id) else {
                continue;
            };
            for e in self.cdt.vertex(h).out_edges() {
                // The edge itself, and the edge opposite `id` in the triangle on its left.
                for edge in [e, e.next()] {
                    if let Some(q) = quad_of(edge.as_undirected().as_directed()) {
                        out.insert((q.a, q.b), q);
                    }
                }
            }
        }
        out.into_values().collect()
    }

    /// The features joined to `id` by an edge, ascending (none when `id` is not in the mesh).
    pub fn neighbours(&self, id: FeatureId) -> Vec<FeatureId> {
        let Some(h) = self.live_handle(id) else {
            return Vec::new();
        };
        let mut out: Vec<FeatureId> = self
            .cdt
            .vertex(h)
            .out_edges()
            .map(|e| e.to().data().id)
            .collect();
        out.sort_unstable();
        out
    }

    /// The corners of the triangle or edge where a feature at `position` would enter the
    /// mesh (outside the convex hull: the ends of a hull edge it faces); `None` when there is
    /// no triangle yet.
    pub fn corners_around(&self, position: Vec2) -> Option<Vec<FeatureId>> {
        let vertex = |h| self.cdt.vertex(h).data().id;
        match self.cdt.locate(Point2::new(position.x, position.y)) {
            PositionInTriangulation::OnFace(f) => {
                Some(self.cdt.face(f).vertices().map(|v| v.data().id).to_vec())
            }
            PositionInTriangulation::OnEdge(e)
            | PositionInTriangulation::OutsideOfConvexHull(e) => {
                let [a, b] = self.cdt.directed_edge(e).vertices();
                Some(vec![a.data().id, b.data().id])
            }
            PositionInTriangulation::OnVertex(h) => Some(vec![vertex(h)]),
            PositionInTriangulation::NoTriangulation => None,
        }
    }

    /// Replaces the edge `a–b` by the other diagonal `c–d` of its quadrilateral (§4.2.2).
    /// Returns false, changing nothing, when it cannot (no such edge, or `c–d` would cross a
    /// kept diagonal).
    pub fn flip(&mut self, quad: &Quad) -> bool {
        let Some(edge) = self.undirected(quad.a, quad.b) else {
            return false;
        };
        let (Some(hc), Some(hd)) = (self.handle(quad.c), self.handle(quad.d)) else {
            return false;
        };
        let was_constraint = self.cdt.is_constraint_edge(edge);
        if was_constraint {
            self.cdt.remove_constraint_edge(edge);
        }
        if self.cdt.can_add_constraint(hc, hd) && !self.cdt.try_add_constraint(hc, hd).is_empty() {
            return true;
        }
        if was_constraint && let (Some(ha), Some(hb)) = (self.handle(quad.a), self.handle(quad.b)) {
            let _ = self.cdt.try_add_constraint(ha, hb);
        }
        false
    }

    /// Number of edges kept against the Delaunay rule by the diagonal test.
    pub fn kept_diagonals(&self) -> usize {
        self.cdt.num_constraints()
    }

    /// Checks the mesh is a valid triangulation holding every inserted feature (for tests).
    pub fn is_valid_with(&self, ids: impl Iterator<Item = FeatureId>) -> bool {
        let mut count = 0;
        for id in ids {
            count += 1;
            match self.handle(id) {
                Some(h)
                    if h.index() < self.cdt.num_vertices()
                        && self.cdt.vertex(h).data().id == id => {}
                _ => return false,
            }
        }
        count == self.cdt.num_vertices() && euler_holds(&self.cdt)
    }
}

/// The quadrilateral of an edge (in the direction spade gives its undirected edge) with a
/// triangle on both sides.
fn quad_of(
    d: spade::handles::DirectedEdgeHandle<'_, MeshVertex, (), spade::CdtEdge<()>, ()>,
) -> Option<Quad> {
    let c = d.opposite_vertex()?;
    let o = d.rev().opposite_vertex()?;
    let (a, b) = edge_key(d.from().data().id, d.to().data().id);
    Some(Quad {
        a,
        b,
        c: c.data().id,
        d: o.data().id,
    })
}

/// Euler's formula for a planar triangulation: V − E + F = 2 (F counts the outer face), or the
/// degenerate collinear case with no inner faces.
fn euler_holds(cdt: &ConstrainedDelaunayTriangulation<MeshVertex>) -> bool {
    let v = cdt.num_vertices() as i64;
    let e = cdt.num_undirected_edges() as i64;
    let f = cdt.num_all_faces() as i64;
    v < 3 || cdt.num_inner_faces() == 0 || v - e + f == 2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_has_one_diagonal_and_flips() {
        let mut m = Mesh::new();
        for (i, (x, y)) in [(0.0, 0.0), (2.0, 0.1), (2.1, 2.0), (0.0, 2.0)]
            .iter()
            .enumerate()
        {
            m.insert(i as FeatureId, Vec2::new(*x, *y)).unwrap();
        }
        assert_eq!(m.edges().len(), 5);
        let q = m.quads();
        assert_eq!(q.len(), 1);
        let quad = q[0];
        assert!(m.flip(&quad));
        assert!(m.has_edge(quad.c, quad.d));
        assert!(!m.has_edge(quad.a, quad.b));
        assert!(m.is_valid_with(0..4));
    }

    #[test]
    fn moving_a_vertex_keeps_ids() {
        let mut m = Mesh::new();
        for i in 0..6 {
            m.insert(i, Vec2::new(f64::from(i), f64::from(i * i % 5)))
                .unwrap();
        }
        m.move_vertex(1, Vec2::new(10.0, -3.0)).unwrap();
        m.move_vertex(5, Vec2::new(-1.0, 7.0)).unwrap();
        assert!(m.is_valid_with(0..6));
        assert_eq!(
            m.insert(9, Vec2::new(10.0, -3.0)),
            Err(MeshError::Duplicate(9, 1))
        );
        assert!(m.is_valid_with(0..6));
        assert!(m.insert(10, Vec2::new(f64::NAN, 0.0)).is_err());
    }
}
