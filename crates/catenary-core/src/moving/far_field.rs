//! Far-field domain ends (docs/theory.md section 2, "Domain ends"): each end of the moving-frame
//! domain carries the condensed static stiffness of the line beyond it instead of a clamp.
//!
//! The line beyond an end is the same two wires with their travelling supports, in the same
//! moving-frame operator (`EI w'''' - (T - rhoA v^2) w'' - beta v w'` per wire, the supports'
//! moving-mass terms), but without inertia: a Dirichlet-to-Neumann map at zero frequency. Its
//! Schur complement on the end node's four DOFs (both wires' w and w'),
//! ```text
//! S = K_II - K_IE K_EE^-1 K_EI,
//! ```
//! depends on where the supports beyond the end are: on the line's shift s = v t. It is tabulated
//! at build over s (one span of a periodic line; the run's range of a line) and interpolated
//! linearly between entries. Where a support crosses the end, S jumps by exactly that support's
//! coupling at the end node, which the domain takes over at the same instant (the supports do
//! not fade with these ends): the table holds both one-sided limits there, so the sum of domain
//! and far field is continuous in s. The quasi-static deflection under the pantograph then
//! reaches beyond the domain instead of being clamped off at its ends (the truncation error of
//! short domains, docs/moving-frame.md). The tables are built by [`super::condensed_line`].

use crate::mesh::SparseVector;

/// Spans of line condensed beyond each end. The static field of a point load falls by orders of
/// magnitude per span across the masts: condensing twelve instead changes the paper case's static
/// deflection by 1.5e-14 of its largest value (`tests/far_field.rs`).
pub const CONDENSED_SPANS: f64 = 6.0;

/// Which end of the domain.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// zeta = domain start: the line behind the trailing pantograph.
    Trailing,
    /// zeta = domain end: the line ahead of the leading pantograph.
    Leading,
}

/// The condensed stiffness of the line beyond one end, over the shift s.
#[derive(Clone, Debug)]
pub struct EndMap {
    /// The end node's DOFs: carrier w, w', contact w, w'.
    pub dofs: [usize; 4],
    /// Shifts s (m), ascending; a crossing appears twice (its two one-sided limits).
    shifts: Vec<f64>,
    /// Row-major 4 x 4 condensed stiffness at each shift (N/m, N/rad, N m/rad).
    stiffness: Vec<[f64; 16]>,
    /// A periodic line's span (m): s is taken modulo it.
    period: Option<f64>,
    /// Which end: at a support's crossing itself the support is the far field's (the domain takes
    /// supports strictly inside it), the limit from before the crossing ahead, from after behind.
    end: End,
}

impl EndMap {
    /// A table: shifts ascending (a crossing twice), S at each.
    pub fn new(dofs: [usize; 4], shifts: Vec<f64>, stiffness: Vec<[f64; 16]>, period: Option<f64>, end: End) -> Self {
        EndMap { dofs, shifts, stiffness, period, end }
    }

    /// S at shift s, interpolated (allocates nothing).
    pub fn at(&self, shift: f64) -> [f64; 16] {
        let s = match self.period {
            Some(l) => shift.rem_euclid(l),
            None => shift,
        };
        let k = match self.end {
            End::Leading => self.shifts.partition_point(|&x| x < s),
            End::Trailing => self.shifts.partition_point(|&x| x <= s),
        };
        let hi = k.clamp(1, self.shifts.len() - 1);
        let lo = hi - 1;
        let (a, b) = (self.shifts[lo], self.shifts[hi]);
        let t = match (b > a, self.end) {
            (true, _) => ((s - a) / (b - a)).clamp(0.0, 1.0),
            // A crossing's two limits (at a table end): the one with the support outside.
            (false, End::Leading) => 0.0,
            (false, End::Trailing) => 1.0,
        };
        let (ka, kb) = (&self.stiffness[lo], &self.stiffness[hi]);
        std::array::from_fn(|i| ka[i] + t * (kb[i] - ka[i]))
    }
}

/// A far-field end's S as four rank-one terms `e_i row_i^T`: (u, v) with u the unit vector on
/// the end DOF i and v row i of S on the end's DOFs.
pub type EndRows = [(SparseVector, SparseVector); 4];

/// Both ends' maps and their terms at the current shift.
#[derive(Clone, Debug)]
pub struct FarField {
    pub trailing: EndMap,
    pub leading: EndMap,
    /// Each end's rows at the current shift, trailing then leading (their u fixed at build, their
    /// v rewritten by [`FarField::update`]).
    rows: [EndRows; 2],
}

impl FarField {
    pub fn new(trailing: EndMap, leading: EndMap) -> Self {
        let rows_of = |map: &EndMap| -> EndRows {
            std::array::from_fn(|i| {
                let (mut u, mut v) = (SparseVector::EMPTY, SparseVector::EMPTY);
                (u.dofs[0], u.coef[0], u.len) = (map.dofs[i], 1.0, 1);
                v.dofs[..4].copy_from_slice(&map.dofs);
                v.len = 4;
                (u, v)
            })
        };
        let rows = [rows_of(&trailing), rows_of(&leading)];
        FarField { trailing, leading, rows }
    }

    /// Evaluates both maps at shift s (m) into the rows. Allocates nothing.
    pub fn update(&mut self, shift: f64) {
        for (rows, map) in self.rows.iter_mut().zip([&self.trailing, &self.leading]) {
            let s = map.at(shift);
            for (i, (_, v)) in rows.iter_mut().enumerate() {
                v.coef[..4].copy_from_slice(&s[4 * i..4 * i + 4]);
            }
        }
    }

    /// One end's rows at the last update.
    pub fn rows(&self, end: End) -> &EndRows {
        match end {
            End::Trailing => &self.rows[0],
            End::Leading => &self.rows[1],
        }
    }
}
