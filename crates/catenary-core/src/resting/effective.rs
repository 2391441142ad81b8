//! The resting frame's effective matrix `cm M + cc C + ck K` with every dropper taut, and its
//! factorisation for a slack set: the wires' band, or on a stitched line the band bordered by the
//! stitch wires' nodes ([`crate::linalg::bordered`]).

use crate::linalg::{BandedLu, BorderedLu, BorderedMatrix, FactorError, LocalSolve};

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
        Ok(match &self.effective_bordered {
            None => EffectiveLu::Band(BandedLu::with_shape_of(&self.effective_all_taut)),
            Some(all_taut) => {
                let mut work = all_taut.clone();
                // Room for every dropper's border entries once more (a slack set's terms).
                work.reserve(8 * self.droppers.len());
                EffectiveLu::Bordered { lu: Box::new(BorderedLu::factor(all_taut)?), work: Box::new(work) }
            }
        })
    }

    /// Factors the effective matrix for a slack set: all droppers taut, minus the slack ones.
    pub(crate) fn factor_effective(&self, slack: &[bool], lu: &mut EffectiveLu) -> Result<(), FactorError> {
        match lu {
            EffectiveLu::Band(lu) => {
                lu.refactor_modified(&self.effective_all_taut, |k| self.subtract_slack_droppers(slack, k))
            }
            EffectiveLu::Bordered { lu, work } => {
                work.copy_from(self.effective_bordered.as_ref().expect("a bordered workspace has its matrix"));
                let (_, _, ck) = self.stepping.scheme.effective_coefficients(self.stepping.time_step);
                for (d, _) in self.droppers.iter().zip(slack).filter(|(_, &s)| s) {
                    let g = &d.elongation;
                    work.add_outer(g.dofs(), g.coefs(), -ck * (d.stiffness - d.stiffness_in(true)));
                }
                lu.refactor(work)
            }
        }
    }
}
