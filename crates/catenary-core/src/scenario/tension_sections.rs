//! `[[catenary.tension_sections]]`: a line made of tension sections, each with its own messenger
//! and contact wire between its anchors, overlapping where the pantograph passes from one contact
//! wire to the next. All quantities SI.

use super::line::{Line, LineSpan};
use super::Catenary;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One tension section: where its first anchor is, how high its anchors are, and its spans.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TensionSection {
    /// Line position of the section's first anchor (m).
    #[schemars(extend("x-unit" = "m", "x-range" = "0 for the first section; inside the previous section, which must end before the next one starts"))]
    pub start: f64,
    /// Height of the section's anchors (both wires) above the contact wire's running height (m):
    /// where the section leaves running at an overlap, its wires rise to them.
    #[schemars(extend("x-unit" = "m"), range(min = 0.05, max = 2.0))]
    pub anchor_height: f64,
    /// The section's spans from its first anchor, as `catenary.line.spans`; each
    /// `contact_wire_height` is above the running height (0: in running), none at the anchor.
    #[schemars(extend("x-range" = "2 ..= 1000 spans"))]
    pub spans: Vec<LineSpan>,
}

impl TensionSection {
    /// Length from anchor to anchor (m), with `default_span` for spans that give none.
    pub fn length(&self, default_span: f64) -> f64 {
        self.spans.iter().map(|s| s.length.unwrap_or(default_span)).sum()
    }

    /// Line position of the section's last anchor (m).
    pub fn end(&self, default_span: f64) -> f64 {
        self.start + self.length(default_span)
    }

    /// The section as a line of its own, in its own coordinates: x from its first anchor, heights
    /// from its anchors' height (its straight reference; the running height is -anchor_height).
    pub fn as_catenary(&self, catenary: &Catenary) -> Catenary {
        let spans = self
            .spans
            .iter()
            .enumerate()
            .map(|(k, span)| LineSpan {
                contact_wire_height: if k == 0 { 0.0 } else { span.contact_wire_height - self.anchor_height },
                ..span.clone()
            })
            .collect();
        Catenary { spans: None, line: Some(Line { spans, repeat: false }), tension_sections: None, ..catenary.clone() }
    }
}
