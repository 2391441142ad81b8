//! One-dimensional mesh shared by both wires, and the interleaved DOF numbering.
//!
//! Node k carries four DOFs, interleaved so that every coupling (beam element, dropper, point force)
//! stays within a half-bandwidth of 7:
//! `4k + 0`: carrier-wire displacement w (m), `4k + 1`: carrier-wire rotation (rad),
//! `4k + 2`: contact-wire displacement w (m), `4k + 3`: contact-wire rotation (rad).

use crate::element::hermite::shape;

/// DOFs per node (two wires x (w, phi)).
pub const DOFS_PER_NODE: usize = 4;
/// Half-bandwidth of every global matrix: node k's first DOF to node k+1's last.
pub const HALF_BANDWIDTH: usize = 2 * DOFS_PER_NODE - 1;

/// Which of the two wires.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wire {
    Carrier,
    Contact,
}

impl Wire {
    /// Offset of the wire's displacement DOF within a node.
    #[inline]
    pub fn offset(self) -> usize {
        match self {
            Wire::Carrier => 0,
            Wire::Contact => 2,
        }
    }
    pub const BOTH: [Wire; 2] = [Wire::Carrier, Wire::Contact];
}

/// Node positions along the line (m); element e spans nodes e and e+1.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Node positions x_k (m), strictly increasing, (n_nodes).
    pub nodes: Vec<f64>,
}

/// Where a point lies: element index and local coordinate xi in [-1, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Location {
    pub element: usize,
    pub xi: f64,
}

impl Mesh {
    /// Nodes at every `required` point (sorted, within [start, end]) and, between consecutive
    /// ones, the fewest equal elements no longer than `target_length` (m).
    pub fn with_required_nodes(start: f64, end: f64, required: &[f64], target_length: f64) -> Mesh {
        let mut breaks: Vec<f64> = Vec::with_capacity(required.len() + 2);
        breaks.push(start);
        breaks.extend(required.iter().copied().filter(|&x| x > start && x < end));
        breaks.push(end);
        breaks.sort_by(f64::total_cmp);
        // Points closer than a micrometre are the same node (dropper at a mast, rounding).
        breaks.dedup_by(|b, a| (*b - *a).abs() < 1e-6);
        let mut nodes = vec![start];
        for pair in breaks.windows(2) {
            let gap = pair[1] - pair[0];
            let count = ((gap / target_length) - 1e-9).ceil().max(1.0) as usize;
            for k in 1..=count {
                nodes.push(if k == count { pair[1] } else { pair[0] + gap * k as f64 / count as f64 });
            }
        }
        Mesh { nodes }
    }

    /// Uniform mesh of `elements` elements on [start, end].
    pub fn uniform(start: f64, end: f64, elements: usize) -> Mesh {
        let h = (end - start) / elements as f64;
        Mesh { nodes: (0..=elements).map(|k| start + h * k as f64).collect() }
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }
    pub fn element_count(&self) -> usize {
        self.nodes.len() - 1
    }
    pub fn dof_count(&self) -> usize {
        DOFS_PER_NODE * self.nodes.len()
    }
    pub fn start(&self) -> f64 {
        self.nodes[0]
    }
    pub fn end(&self) -> f64 {
        *self.nodes.last().expect("mesh has nodes")
    }
    #[inline]
    pub fn element_length(&self, e: usize) -> f64 {
        self.nodes[e + 1] - self.nodes[e]
    }
    pub fn min_element_length(&self) -> f64 {
        (0..self.element_count()).map(|e| self.element_length(e)).fold(f64::INFINITY, f64::min)
    }
    pub fn max_element_length(&self) -> f64 {
        (0..self.element_count()).map(|e| self.element_length(e)).fold(0.0, f64::max)
    }

    /// Global displacement DOF of `wire` at node k.
    #[inline]
    pub fn displacement_dof(&self, node: usize, wire: Wire) -> usize {
        DOFS_PER_NODE * node + wire.offset()
    }

    /// The four global DOFs `[w1, phi1, w2, phi2]` of `wire` on element e.
    #[inline]
    pub fn element_dofs(&self, e: usize, wire: Wire) -> [usize; 4] {
        let d0 = DOFS_PER_NODE * e + wire.offset();
        let d1 = d0 + DOFS_PER_NODE;
        [d0, d0 + 1, d1, d1 + 1]
    }

    /// Node index at position x, if a node lies within 1 µm of it.
    pub fn node_at(&self, x: f64) -> Option<usize> {
        let k = self.nodes.partition_point(|&n| n < x - 1e-6);
        (k < self.nodes.len() && (self.nodes[k] - x).abs() < 1e-6).then_some(k)
    }

    /// Element containing x (clamped to the mesh) and the local coordinate. O(log n).
    #[inline]
    pub fn locate(&self, x: f64) -> Location {
        let k = self.nodes.partition_point(|&n| n <= x);
        let e = k.saturating_sub(1).min(self.element_count() - 1);
        self.local(e, x)
    }

    /// Like [`Mesh::locate`], starting the search from a previous element: O(1) when the point moves
    /// by less than an element per call (a pantograph, a travelling dropper).
    #[inline]
    pub fn locate_from(&self, hint: usize, x: f64) -> Location {
        let last = self.element_count() - 1;
        let mut e = hint.min(last);
        while e > 0 && x < self.nodes[e] {
            e -= 1;
        }
        while e < last && x >= self.nodes[e + 1] {
            e += 1;
        }
        self.local(e, x)
    }

    fn local(&self, e: usize, x: f64) -> Location {
        let (x0, x1) = (self.nodes[e], self.nodes[e + 1]);
        let xi = (2.0 * (x - x0) / (x1 - x0) - 1.0).clamp(-1.0, 1.0);
        Location { element: e, xi }
    }

    /// Interpolation vector of `wire`'s displacement at x: `w(x) = g . q`.
    #[inline]
    pub fn displacement_at(&self, loc: Location, wire: Wire) -> SparseVector {
        let s = shape(loc.xi, self.element_length(loc.element));
        let mut g = SparseVector::EMPTY;
        g.push4(self.element_dofs(loc.element, wire), s.n, 1.0);
        g
    }

    /// Interpolation vector of `wire`'s slope dw/dx at x.
    #[inline]
    pub fn slope_at(&self, loc: Location, wire: Wire) -> SparseVector {
        let s = shape(loc.xi, self.element_length(loc.element));
        let mut g = SparseVector::EMPTY;
        g.push4(self.element_dofs(loc.element, wire), s.dn, 1.0);
        g
    }

    /// Interpolation vector of `wire`'s curvature d2w/dx2 at x.
    #[inline]
    pub fn curvature_at(&self, loc: Location, wire: Wire) -> SparseVector {
        let s = shape(loc.xi, self.element_length(loc.element));
        let mut g = SparseVector::EMPTY;
        g.push4(self.element_dofs(loc.element, wire), s.d2n, 1.0);
        g
    }

    /// Dropper elongation vector at x: `(w_carrier - w_contact)(x) = g . q`.
    #[inline]
    pub fn relative_displacement_at(&self, loc: Location) -> SparseVector {
        let s = shape(loc.xi, self.element_length(loc.element));
        let mut g = SparseVector::EMPTY;
        g.push4(self.element_dofs(loc.element, Wire::Carrier), s.n, 1.0);
        g.push4(self.element_dofs(loc.element, Wire::Contact), s.n, -1.0);
        g
    }
}

/// A point coupling through the shape functions (a force, spring or mass at an arbitrary position):
/// a quantity at x on one wire is `N(x) . q_e` over the element containing x, a coupling between
/// the wires at x (a dropper) `g = [N_carrier, -N_contact]` over the element's eight DOFs. Sparse
/// coefficient vector with at most 8 entries: `value = sum coef[k] * q[dofs[k]]`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SparseVector {
    /// Global DOF indices, (len).
    pub dofs: [usize; 8],
    /// Coefficients (dimensionless for displacement DOFs, m for rotations), (len).
    pub coef: [f64; 8],
    /// Number of entries used.
    pub len: usize,
}

impl SparseVector {
    pub const EMPTY: SparseVector = SparseVector { dofs: [0; 8], coef: [0.0; 8], len: 0 };

    /// Appends the four entries `scale * n` on `dofs`.
    #[inline]
    pub fn push4(&mut self, dofs: [usize; 4], n: [f64; 4], scale: f64) {
        for k in 0..4 {
            self.dofs[self.len] = dofs[k];
            self.coef[self.len] = scale * n[k];
            self.len += 1;
        }
    }

    #[inline]
    pub fn dofs(&self) -> &[usize] {
        &self.dofs[..self.len]
    }
    #[inline]
    pub fn coefs(&self) -> &[f64] {
        &self.coef[..self.len]
    }

    /// First and last mesh node of the entries ((0, 0) when empty).
    #[inline]
    pub fn node_range(&self) -> (usize, usize) {
        let nodes = self.dofs().iter().map(|d| d / DOFS_PER_NODE);
        (nodes.clone().min().unwrap_or(0), nodes.max().unwrap_or(0))
    }

    /// `e_dof - self`: a stitch-wire node above this wire point, the elongation of what joins
    /// them (a tie at a clamp, a dropper hanging from the node).
    #[inline]
    pub fn node_less(mut self, dof: usize) -> SparseVector {
        for c in &mut self.coef[..self.len] {
            *c = -*c;
        }
        self.dofs[self.len] = dof;
        self.coef[self.len] = 1.0;
        self.len += 1;
        self
    }

    /// g . q
    #[inline]
    pub fn dot(&self, q: &[f64]) -> f64 {
        (0..self.len).map(|k| self.coef[k] * q[self.dofs[k]]).sum()
    }

    /// y += s * g
    #[inline]
    pub fn scatter_add(&self, s: f64, y: &mut [f64]) {
        for k in 0..self.len {
            y[self.dofs[k]] += s * self.coef[k];
        }
    }
}
