//! Static elasticity of the contact wire: the uplift per unit of a static upward force at the
//! contact wire, along one or more spans (docs/theory.md section 1, the static elasticity). The
//! figure a catenary designer judges a line by first: its maximum, minimum and uniformity
//! coefficient `(e_max - e_min) / (e_max + e_min)`.
//!
//! Each point is a static solution of the resting section under gravity and the force, with the
//! one-sided droppers' slack set found again (a pushed-up contact wire unloads the droppers near
//! the force): `e(x) = (w_contact,F(x) - w_contact,0(x)) / F`. A periodic line (a moving-frame
//! scenario) is evaluated on a section of [`PERIODIC_MARGIN_SPANS`] spans either side of the
//! spans reported, so that the anchored ends do not reach them.

use crate::error::ModelError;
use crate::mesh::Wire;
use crate::resting::RestingModel;
use crate::scenario::{Frame, Scenario};
use crate::statics::{solve_statics_under, static_line};

/// Spans added on each side of the reported spans of a periodic line: on the EN 50318 line the
/// profile then matches a 13-span section's centre span within 0.1 % of its maximum
/// (`tests/elasticity.rs`).
pub const PERIODIC_MARGIN_SPANS: usize = 3;

/// What to evaluate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticityRequest {
    /// Upward static force on the contact wire (N), for example the pantograph's static uplift.
    pub uplift_force: f64,
    /// Spans reported, centred in the section.
    pub spans: usize,
    /// Distance between evaluated points (m); each span's first mast is a point.
    pub spacing: f64,
}

/// The elasticity along the reported spans.
#[derive(Clone, Debug, PartialEq)]
pub struct ElasticityProfile {
    /// Force the profile was computed with (N).
    pub uplift_force: f64,
    /// Evaluated positions, from the first reported span's first mast (m), (n_points).
    pub positions: Vec<f64>,
    /// Contact-wire uplift under the force (m), (n_points).
    pub uplift: Vec<f64>,
    /// Elasticity `uplift / force` (m/N), (n_points).
    pub elasticity: Vec<f64>,
    /// Droppers slack under the force at each point, (n_points).
    pub slack_droppers: Vec<usize>,
    /// Mast positions of the reported spans, from the first one (m), (spans + 1).
    pub masts: Vec<f64>,
    /// Spans of the section solved, and the first reported one (0-based).
    pub section_spans: usize,
    pub first_span: usize,
}

impl ElasticityProfile {
    /// Largest elasticity (m/N).
    pub fn maximum(&self) -> f64 {
        self.elasticity.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
    /// Smallest elasticity (m/N).
    pub fn minimum(&self) -> f64 {
        self.elasticity.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// Uniformity coefficient `(e_max - e_min) / (e_max + e_min)` (1).
    pub fn uniformity(&self) -> f64 {
        let (max, min) = (self.maximum(), self.minimum());
        (max - min) / (max + min)
    }
    /// Mean elasticity over the evaluated points (m/N).
    pub fn mean(&self) -> f64 {
        self.elasticity.iter().sum::<f64>() / self.elasticity.len() as f64
    }
}

/// The resting section the profile is solved on: the scenario's own section, or a periodic
/// line's `spans` with margins. Returns the section scenario and its first reported span.
fn section(scenario: &Scenario, spans: usize) -> Result<(Scenario, usize), ModelError> {
    let mut section = scenario.clone();
    let first = match scenario.frame {
        Frame::Moving if scenario.catenary.line.is_none() => {
            section.frame = Frame::Resting;
            section.moving_frame = None;
            section.catenary.spans = Some(spans + 2 * PERIODIC_MARGIN_SPANS);
            PERIODIC_MARGIN_SPANS
        }
        // A resting section, or a line (its own section in both frames).
        _ => {
            section.frame = Frame::Resting;
            section.moving_frame = None;
            let total = scenario.catenary.section_spans();
            if spans > total {
                return Err(ModelError::Request {
                    what: "elasticity spans".into(),
                    value: spans.to_string(),
                    range: format!("1 ..= the section's {total} spans (catenary.spans or catenary.line.spans)"),
                });
            }
            (total - spans) / 2
        }
    };
    Ok((section, first))
}

fn check(request: &ElasticityRequest, span_length: f64) -> Result<(), ModelError> {
    let fail = |what: &str, value: String, range: &str| {
        Err(ModelError::Request { what: format!("elasticity {what}"), value, range: range.to_string() })
    };
    if !(request.uplift_force.is_finite() && request.uplift_force > 0.0 && request.uplift_force <= 1.0e4) {
        return fail("uplift force", format!("{} N", request.uplift_force), "0 < F <= 1e4 N");
    }
    if !(1..=1000).contains(&request.spans) {
        return fail("spans", request.spans.to_string(), "1 ..= 1000");
    }
    if !(request.spacing.is_finite() && request.spacing >= 1e-3 && request.spacing <= span_length) {
        return fail(
            "spacing",
            format!("{} m", request.spacing),
            &format!("1e-3 m ..= the span length {span_length} m"),
        );
    }
    Ok(())
}

/// The static elasticity of a validated scenario's contact wire along `request.spans` spans.
pub fn static_elasticity(scenario: &Scenario, request: &ElasticityRequest) -> Result<ElasticityProfile, ModelError> {
    let span = scenario.catenary.span_length;
    check(request, span)?;
    let (section, first_span) = section(scenario, request.spans)?;
    let cat = &section.catenary;
    let (structure, design, unloaded) = static_line(cat, RestingModel::mesh_for(&section), section.load.gravity)?;
    // The reported spans' masts from the first one's, and the evaluated points (m).
    let masts: Vec<f64> = structure.mast_positions[first_span..=first_span + request.spans].to_vec();
    let origin = masts[0];
    let mut points = Vec::new();
    for pair in masts.windows(2) {
        let length = pair[1] - pair[0];
        let per_span = (length / request.spacing).round().max(1.0) as usize;
        // A periodic section's points as k L / n from the first mast (bit for bit as before).
        let start = points.len() as f64;
        points.extend((0..per_span).map(|i| {
            if cat.line.is_none() {
                (start + i as f64) * span / per_span as f64
            } else {
                pair[0] - origin + i as f64 * length / per_span as f64
            }
        }));
    }
    points.push(masts[masts.len() - 1] - origin);
    let count = points.len();
    let mut profile = ElasticityProfile {
        uplift_force: request.uplift_force,
        positions: Vec::with_capacity(count),
        uplift: Vec::with_capacity(count),
        elasticity: Vec::with_capacity(count),
        slack_droppers: Vec::with_capacity(count),
        masts: masts.iter().map(|m| m - origin).collect(),
        section_spans: cat.section_spans(),
        first_span,
    };
    for x in points {
        let g = structure.mesh.displacement_at(structure.mesh.locate(origin + x), Wire::Contact);
        let mut load = vec![0.0; structure.dof_count()];
        g.scatter_add(request.uplift_force, &mut load);
        structure.zero_constrained(&mut load);
        let loaded = solve_statics_under(&structure, cat, &design, Some(&load))?;
        let uplift = g.dot(&loaded.displacement) - g.dot(&unloaded.displacement);
        profile.positions.push(x);
        profile.uplift.push(uplift);
        profile.elasticity.push(uplift / request.uplift_force);
        profile.slack_droppers.push(loaded.dropper_slack.iter().filter(|&&s| s).count());
    }
    Ok(profile)
}
