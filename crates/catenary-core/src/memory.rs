//! What a run will need in memory, estimated from the scenario before anything large is
//! allocated, so that a run too large for the machine is refused with a named error instead of
//! aborting (or swapping) half-way.
//!
//! The model's share is its degrees of freedom times a per-DOF size per frame, measured with a
//! peak-tracking allocator over building and stepping (`tests/memory.rs` checks the estimate lies
//! between 1 and 1.5 times the measured peak); in the moving frame, the larger of that and the
//! transient of solving the line's statics on a resting section, which dominates when the domain
//! is short against the section or meshed coarser than it. The recorder's share is exact (it
//! reserves every sample up front, [`Recorder::bytes`]).

use crate::error::ModelError;
use crate::moving::line_statics::LineStatics;
use crate::moving::MovingModel;
use crate::record::Recorder;
use crate::resting::RestingModel;
use crate::scenario::{Frame, Scenario};
use crate::simulation::OutputWidths;

/// Heap bytes per DOF of a built resting-frame simulation (measured peak: 800-811 B).
const RESTING_BYTES_PER_DOF: f64 = 950.0;
/// Heap bytes per DOF of a built moving-frame simulation (measured peak: 1187-1222 B).
const MOVING_BYTES_PER_DOF: f64 = 1450.0;
/// While the moving model solves its statics: heap bytes per DOF of the domain built so far, and
/// per DOF of the statics section (fitted peaks: 361 and 652 B; the slack covers what the fit
/// leaves out).
const MOVING_BYTES_PER_DOF_AT_STATICS: f64 = 450.0;
const STATICS_BYTES_PER_DOF: f64 = 820.0;
/// Fixed part (tables, statics, pattern, scratch): 512 KiB.
const FIXED_BYTES: f64 = 524288.0;
/// The per-step timing buffer holds at most this many bytes (`run.rs`).
const TIMING_BYTES: f64 = 4.0 * 1048576.0;

/// Estimated heap use of a run (bytes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MemoryEstimate {
    /// Degrees of freedom of the model.
    pub dof: usize,
    /// Matrices, factorisations, state and workspace.
    pub model_bytes: f64,
    /// The recorder's buffers for the whole run.
    pub recording_bytes: f64,
}

impl MemoryEstimate {
    /// The estimate for a validated scenario (builds only its mesh).
    pub fn for_scenario(scenario: &Scenario) -> MemoryEstimate {
        let cat = &scenario.catenary;
        let droppers_per_span = cat.droppers.positions.len();
        let pantographs = scenario.pantograph.as_ref().map_or(1, |p| p.pantograph_count());
        let (dof, per_dof, widths) = match scenario.frame {
            Frame::Resting => {
                let spans = cat.section_spans();
                let sections = cat.tension_sections.as_ref().map_or(1, |t| t.len());
                let widths = OutputWidths {
                    supports: spans + sections,
                    droppers: spans * droppers_per_span,
                    pantographs,
                    sections,
                };
                (RestingModel::mesh_for(scenario).dof_count(), RESTING_BYTES_PER_DOF, widths)
            }
            Frame::Moving => {
                let domain = scenario.moving_domain().expect("validated: moving frame has its table");
                let spans_in_domain = (domain.length() / cat.span_length).ceil() as usize + 2;
                let widths = OutputWidths {
                    supports: 1,
                    droppers: spans_in_domain * droppers_per_span,
                    pantographs,
                    sections: 1,
                };
                (MovingModel::mesh_for(scenario).dof_count(), MOVING_BYTES_PER_DOF, widths)
            }
        };
        // Each pantograph keeps an influence vector over the DOFs (contact.rs).
        let per_dof = per_dof + if scenario.pantograph.is_some() { 8.0 * pantographs as f64 } else { 0.0 };
        let mut model_bytes = per_dof * dof as f64;
        if scenario.frame == Frame::Moving {
            let section = LineStatics::section(cat);
            let statics_dof = RestingModel::section_mesh(&section, scenario.mesh.target_element_length).dof_count();
            let at_statics = MOVING_BYTES_PER_DOF_AT_STATICS * dof as f64 + STATICS_BYTES_PER_DOF * statics_dof as f64;
            model_bytes = model_bytes.max(at_statics);
        }
        let recording_bytes =
            Recorder::bytes(&scenario.outputs, scenario.integrator.time_step, scenario.step_count(), widths);
        MemoryEstimate { dof, model_bytes: FIXED_BYTES + model_bytes, recording_bytes }
    }

    /// Model, recorder and timing buffers (bytes).
    pub fn total_bytes(&self) -> f64 {
        self.model_bytes + self.recording_bytes + TIMING_BYTES
    }

    /// `ModelError::Memory` when the run (`with_recording`: with its recorder) needs more than
    /// `available_bytes`.
    pub fn check(&self, available_bytes: u64, with_recording: bool) -> Result<(), ModelError> {
        let needed = if with_recording { self.total_bytes() } else { self.model_bytes };
        if needed <= available_bytes as f64 {
            return Ok(());
        }
        let advice = if with_recording && self.recording_bytes > self.model_bytes {
            format!(
                "the recording takes {:.3} GB: record fewer signals (outputs.signals), sample less often \
                 (outputs.sample_interval) or shorten integrator.duration",
                self.recording_bytes * 1e-9
            )
        } else {
            format!(
                "the model has {} DOF: use a coarser mesh (mesh.target_element_length) or a shorter section",
                self.dof
            )
        };
        Err(ModelError::Memory { needed_bytes: needed, available_bytes, advice })
    }
}
