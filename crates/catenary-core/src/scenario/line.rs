//! `[catenary.line]`: a line of spans that differ from each other (lengths, heights, dropper
//! layouts), in place of `catenary.spans` identical spans. All quantities SI.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A line of spans in order; the wires, masts, steady arms and dropper law of `[catenary]` hold
/// along all of it, each span may give its own geometry. Its first and last supports are the
/// anchors at the reference heights (contact wire 0, system height `catenary.encumbrance`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Line {
    /// The spans from the line's first support on, (n_spans).
    #[schemars(extend("x-range" = "1 ..= 10000 spans"))]
    pub spans: Vec<LineSpan>,
    /// In the moving frame, repeat the spans endlessly as a periodic pattern (a line that loops,
    /// for runs of any length); otherwise the domain travels the line once, end to end. The
    /// resting frame simulates the spans once. Default false.
    #[serde(default)]
    pub repeat: bool,
}

/// One span: its length, the heights at its first support, its droppers.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LineSpan {
    /// Span length, support to support (m). Default `catenary.span_length`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m"), range(min = 1.0, max = 1000.0))]
    pub length: Option<f64>,
    /// Contact-wire height at the span's first support above the reference height of the line's
    /// anchors (m; negative is lower, as under a bridge). Heights are linear between supports.
    /// Default 0; 0 at the first span (an anchor).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m", "x-range" = "-2 ..= 2 m; 0 in the first span (the line's anchor)"))]
    pub contact_wire_height: f64,
    /// System height at the span's first support: messenger support above the contact wire (m).
    /// Default `catenary.encumbrance`, which the first span must keep (an anchor).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "0.05 ..= 10 m; catenary.encumbrance in the first span (the line's anchor)"))]
    pub encumbrance: Option<f64>,
    /// Dropper positions from the span's first support (m), strictly increasing, each strictly
    /// inside the span. Default `catenary.droppers.positions` (then the span keeps the default
    /// length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "strictly increasing, each strictly between 0 and the span's length"))]
    pub dropper_positions: Option<Vec<f64>>,
    /// Target contact-wire pre-sag at mid-span of this span (m, positive down), a parabola through
    /// zero at its supports; for lines designed from a pre-sag. Default: the line's design.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "-0.1 ..= 0.9 × the span's system height"))]
    pub pre_sag: Option<f64>,
    /// Target contact-wire pre-sag at each of this span's droppers (m, positive down); for lines
    /// designed from a pre-sag. Default: the line's design.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "one per dropper of the span, each -0.1 ..= 0.9 × the span's system height"))]
    pub pre_sag_at_droppers: Option<Vec<f64>>,
    /// Unstretched lengths of this span's droppers (m); for lines whose lengths are given.
    /// Default `catenary.droppers.unstretched_lengths`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "one per dropper of the span, each 1e-3 ..= 2 × the span's system height"))]
    pub unstretched_lengths: Option<Vec<f64>>,
}
