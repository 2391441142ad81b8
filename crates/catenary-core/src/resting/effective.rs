//! The resting frame's effective matrix `cm M + cc C + ck K` with every dropper taut, and its
//! factorisation for a slack set: the wires' band, or on a stitched line the band bordered by the
//! stitch wires' nodes ([`crate::linalg::bordered`]).

use crate::assemble::Structure;
use crate::dropper::Dropper;
use crate::linalg::{BandedLu, BandedMatrix, BorderedLu, BorderedMatrix, FactorError, LocalSolve};

/// The effective matrix with every dropper taut: the wires' band, or on a stitched line the band
/// bordered by the stitch wires' nodes.
#[derive(Clone, Debug)]
pub(crate) enum EffectiveMatrix {
    Band(BandedMatrix),
    Bordered(BorderedMatrix),
}

impl EffectiveMatrix {
    /// `band` (`cm M + cc C + ck K` of the wires) with every dropper taut, bordered on a stitched
    /// line by the stitch wires' `cm M_s + ck K_s`.
    pub(crate) fn all_taut(s: &Structure, mut band: BandedMatrix, droppers: &[Dropper], (cm, ck): (f64, f64)) -> Self {
        if s.stitch.node_count() == 0 {
            for d in droppers {
                let g = &d.elongation;
                band.add_outer(g.dofs(), g.coefs(), g.dofs(), g.coefs(), ck * d.stiffness);
            }
            return EffectiveMatrix::Band(band);
        }
        let mut m = BorderedMatrix::new(band, s.stitch.node_count());
        for d in droppers {
            let g = &d.elongation;
            m.add_outer(g.dofs(), g.coefs(), ck * d.stiffness);
        }
        s.stitch.add_effective(s.dof_count(), cm, ck, &mut m);
        EffectiveMatrix::Bordered(m)
    }
}

/// The factorisation the step solves with, and (bordered) the matrix it was refactored from.
#[derive(Clone, Debug)]
pub(crate) enum EffectiveLu {
    Band(BandedLu),
    Bordered { lu: Box<BorderedLu>, work: Box<BorderedMatrix> },
}

impl EffectiveLu {
    pub(crate) fn solve_in_place(&self, x: &mut [f64]) {
        match self {
            EffectiveLu::Band(lu) => lu.solve_in_place(x),
            EffectiveLu::Bordered { lu, .. } => lu.solve_in_place(x),
        }
    }

    pub(crate) fn local(&mut self) -> &mut dyn LocalSolve {
        match self {
            EffectiveLu::Band(lu) => lu,
            EffectiveLu::Bordered { lu, .. } => lu.as_mut(),
        }
    }
}

impl super::RestingModel {
    /// A factorisation workspace for this model's effective matrix (factored for all droppers
    /// taut; [`super::RestingModel::factor_effective`] then takes a slack set).
    pub(crate) fn effective_lu(&self) -> Result<EffectiveLu, FactorError> {
        Ok(match &self.effective {
            EffectiveMatrix::Band(all_taut) => EffectiveLu::Band(BandedLu::with_shape_of(all_taut)),
            EffectiveMatrix::Bordered(all_taut) => {
                let mut work = all_taut.clone();
                // Room for every dropper's border entries once more (a slack set's terms).
                work.reserve(8 * self.droppers.len());
                EffectiveLu::Bordered { lu: Box::new(BorderedLu::factor(all_taut)?), work: Box::new(work) }
            }
        })
    }

    /// Factors the effective matrix for a slack set: all droppers taut, minus the slack ones.
    pub(crate) fn factor_effective(&self, slack: &[bool], lu: &mut EffectiveLu) -> Result<(), FactorError> {
        match (lu, &self.effective) {
            (EffectiveLu::Band(lu), EffectiveMatrix::Band(all_taut)) => {
                lu.refactor_modified(all_taut, |k| self.subtract_slack_droppers(slack, k))
            }
            (EffectiveLu::Bordered { lu, work }, EffectiveMatrix::Bordered(all_taut)) => {
                work.copy_from(all_taut);
                let (_, _, ck) = self.stepping.scheme.effective_coefficients(self.stepping.time_step);
                for (d, _) in self.droppers.iter().zip(slack).filter(|(_, &s)| s) {
                    let g = &d.elongation;
                    work.add_outer(g.dofs(), g.coefs(), -ck * (d.stiffness - d.stiffness_in(true)));
                }
                lu.refactor(work)
            }
            _ => unreachable!("the workspace comes from this model's effective_lu"),
        }
    }
}
