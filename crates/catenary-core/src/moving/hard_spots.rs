//! Hard spots in the moving frame: concentrated masses on the contact wire at line positions,
//! not periodic. Each travels through the domain as a point mass ([`super::travelling`]); its
//! weight's static sag, which the periodic statics cannot hold, is solved once on a resting section
//! around it and added to the contact wire's static height as a geometric deviation, like an
//! irregularity (docs/theory.md section 2, hard spots).
//!
//! The droppers near a hard spot carry part of its weight: their static tensions are the
//! periodic line's plus the change the same section solve gives, by the dropper's number along
//! the line, so that a one-sided dropper slackens where it would on the resting line.

use crate::error::ModelError;
use crate::irregularity::HeightDeviation;
use crate::mesh::Wire;
use crate::scenario::{Catenary, Irregularity};
use crate::statics::{solve_statics_under, static_line};

/// Spans of the section a sag is solved on, the hard spot in the middle one, and the spans either
/// side of it the sag is kept over (beyond, the masts have taken it to under 1e-4 of its peak:
/// `tests/moving.rs`).
const SECTION_SPANS: usize = 7;
const CENTRAL_SPAN: usize = 3;
const KEPT_SPANS: f64 = 2.5;

/// The line's hard spots, sorted by position, with their static sags.
#[derive(Clone, Debug, Default)]
pub struct HardSpots {
    /// (line position (m), mass (kg)), sorted by position.
    pub spots: Vec<(f64, f64)>,
    /// The contact wire's static sag under each spot's weight, in line positions (m).
    sags: Vec<HeightDeviation>,
    /// How far a sag reaches either side of its spot (m).
    reach: f64,
    /// (dropper number along the line, change of its static linear force F_lin (N)), sorted by
    /// number, the spots' contributions summed.
    pub dropper_force_change: Vec<(i64, f64)>,
}

impl HardSpots {
    /// The hard spots of `catenary` and their sags on the line's own mesh spacing.
    pub fn build(catenary: &Catenary, element_length: f64, gravity: bool) -> Result<Self, ModelError> {
        let mut spots: Vec<(f64, f64)> = catenary
            .irregularity
            .as_ref()
            .map_or_else(Vec::new, |irr| irr.hard_spots.iter().map(|h| (h.position, h.mass)).collect());
        spots.sort_by(|a, b| a.0.total_cmp(&b.0));
        let l = catenary.span_length;
        let reach = KEPT_SPANS * l;
        // A whole line's statics hold its hard spots already (moving/line_statics.rs).
        if spots.is_empty() || !gravity || catenary.line.is_some() {
            return Ok(HardSpots { spots, sags: Vec::new(), reach, dropper_force_change: Vec::new() });
        }
        let per_span = catenary.droppers.positions.len();
        let mut changes: Vec<(i64, f64)> = Vec::new();
        let mut section = catenary.clone();
        section.spans = Some(SECTION_SPANS);
        section.irregularity = None;
        let mesh = crate::resting::RestingModel::section_mesh(&section, element_length);
        let (structure, design, unloaded) = static_line(&section, mesh, true)?;
        let sags = spots
            .iter()
            .map(|&(position, mass)| {
                let local = CENTRAL_SPAN as f64 * l + position.rem_euclid(l);
                let g = structure.mesh.displacement_at(structure.mesh.locate(local), Wire::Contact);
                let mut load = vec![0.0; structure.dof_count()];
                g.scatter_add(-mass * crate::scenario::load::GRAVITY, &mut load);
                structure.zero_constrained(&mut load);
                let loaded = solve_statics_under(&structure, &section, &design, Some(&load))?;
                // Section dropper k is dropper (span j + k / n - central, k % n) of the line.
                let span = (position / l).floor() as i64;
                for (k, (after, before)) in
                    loaded.dropper_linear_force.iter().zip(&unloaded.dropper_linear_force).enumerate()
                {
                    let line_span = span + (k / per_span) as i64 - CENTRAL_SPAN as i64;
                    changes.push((line_span * per_span as i64 + (k % per_span) as i64, after - before));
                }
                let (positions, deviations): (Vec<f64>, Vec<f64>) = structure
                    .mesh
                    .nodes
                    .iter()
                    .enumerate()
                    .filter(|(_, &x)| (x - local).abs() <= reach)
                    .map(|(k, &x)| {
                        let dof = structure.mesh.displacement_dof(k, Wire::Contact);
                        (position + (x - local), loaded.displacement[dof] - unloaded.displacement[dof])
                    })
                    .unzip();
                let profile = Irregularity {
                    positions: Some(positions),
                    deviations: Some(deviations),
                    ..Irregularity::default()
                };
                Ok(HeightDeviation::compile(&profile, (0.0, 0.0)).expect("a profile"))
            })
            .collect::<Result<Vec<_>, ModelError>>()?;
        changes.sort_by_key(|c| c.0);
        let mut dropper_force_change: Vec<(i64, f64)> = Vec::new();
        for (id, change) in changes {
            match dropper_force_change.last_mut() {
                Some(last) if last.0 == id => last.1 += change,
                _ => dropper_force_change.push((id, change)),
            }
        }
        Ok(HardSpots { spots, sags, reach, dropper_force_change })
    }

    /// The hard spots' static sag of the contact wire at line position x: (m, 1, 1/m).
    #[inline]
    pub fn sag(&self, x: f64) -> (f64, f64, f64) {
        let first = self.spots.partition_point(|s| s.0 < x - self.reach);
        let mut total = (0.0, 0.0, 0.0);
        for (k, spot) in self.spots[first..].iter().enumerate() {
            if spot.0 > x + self.reach {
                break;
            }
            if let Some(sag) = self.sags.get(first + k) {
                let (d, s, c) = sag.at(x);
                total = (total.0 + d, total.1 + s, total.2 + c);
            }
        }
        total
    }

    /// The change of dropper `id`'s static linear force from the hard spots (N; 0 far from them).
    #[inline]
    pub fn dropper_force_change(changes: &[(i64, f64)], id: i64) -> f64 {
        changes.binary_search_by_key(&id, |c| c.0).map_or(0.0, |k| changes[k].1)
    }

    /// Most of the sorted `spots` within any stretch of `length` (m) of the line.
    pub fn most_within(spots: &[(f64, f64)], length: f64) -> usize {
        (0..spots.len())
            .map(|a| spots[a..].iter().take_while(|s| s.0 - spots[a].0 <= length).count())
            .max()
            .unwrap_or(0)
    }
}
