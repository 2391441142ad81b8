//! The line's geometry with every support at its line position: the masts with their heights and
//! the droppers with their design, compiled once from `[catenary]` for both frames. A section of
//! `spans` identical spans repeats one span's pattern; a `[catenary.line]` lists its spans
//! (docs/theory.md section 1, lines of differing spans).
//!
//! Heights are measured from each wire's reference: the contact wire's is height 0, the
//! messenger's `catenary.encumbrance` above it. A support at contact-wire height h with system
//! height e holds the messenger at `h + e - encumbrance` from its reference: the mast spring's rest
//! position. The line's anchors (its end supports) are at the references.

use crate::scenario::{Catenary, LineSpan, PreSagDesign};
use crate::supports::{span_pattern, PatternEntry, SupportKind};

/// Target contact-wire height at x (m) in a span of length `span_length` (m) repeated from x = 0:
/// a parabola through 0 at the masts, `-pre_sag` (m) mid-span.
pub fn pre_sag_height(span_length: f64, pre_sag: f64, x: f64) -> f64 {
    let l = span_length;
    let s = x.rem_euclid(l);
    -pre_sag * 4.0 * s * (l - s) / (l * l)
}

/// A mast: its line position and heights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportSite {
    /// Line position (m).
    pub position: f64,
    /// Contact-wire design height at the support (m): the steady arm's rest position.
    pub contact_wire_height: f64,
    /// Messenger support above the messenger's reference (m): the mast spring's rest position.
    pub carrier_height: f64,
}

/// How a dropper's unstretched length is found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DropperDesign {
    /// Designed so that the static contact wire is at this height at the dropper (m).
    TargetHeight(f64),
    /// Given (m).
    Length(f64),
}

/// A dropper: line position and design.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropperSite {
    /// Line position (m).
    pub position: f64,
    pub design: DropperDesign,
}

/// Every support of a line or section, ordered by position.
#[derive(Clone, Debug, PartialEq)]
pub struct LineLayout {
    /// The masts, first to last, (n_spans + 1).
    pub supports: Vec<SupportSite>,
    /// Every dropper, in order, (n_droppers).
    pub droppers: Vec<DropperSite>,
    /// Every support entry (masts with their arms and dampers, droppers by their index in
    /// `droppers`, clamp masses) at its line position, ordered by position.
    pub sites: Vec<PatternEntry>,
    /// Line length, first mast to last (m).
    pub length: f64,
}

impl LineLayout {
    /// The layout of `catenary`'s section: its `line`, or `spans` copies of its span.
    pub fn of(catenary: &Catenary) -> LineLayout {
        let spans: Vec<LineSpan> = match &catenary.line {
            Some(line) => line.spans.clone(),
            None => vec![LineSpan::default(); catenary.section_spans()],
        };
        let mut layout = LineLayout { supports: Vec::new(), droppers: Vec::new(), sites: Vec::new(), length: 0.0 };
        let periodic = catenary.line.is_none();
        let mut start = 0.0;
        for (k, span) in spans.iter().enumerate() {
            let length = span.length.unwrap_or(catenary.span_length);
            // A repeated span is placed at k L, bit for bit the positions the periodic line uses.
            let x0 = if periodic { k as f64 * catenary.span_length } else { start };
            let here = layout.support(catenary, x0, span);
            let next_height = spans.get(k + 1).map_or(0.0, |s| s.contact_wire_height);
            let positions = span.dropper_positions.as_deref().unwrap_or(&catenary.droppers.positions);
            let first_dropper = layout.droppers.len();
            for (i, &offset) in positions.iter().enumerate() {
                let x = x0 + offset;
                // Contact-wire height linear between the supports, less the span's pre-sag.
                let chord = here.contact_wire_height + (next_height - here.contact_wire_height) * offset / length;
                let design = match Self::span_design(catenary, span) {
                    SpanDesign::Lengths(lengths) => DropperDesign::Length(lengths[i]),
                    SpanDesign::PreSag(PreSagDesign::AtDroppers(table)) => {
                        DropperDesign::TargetHeight(chord - table[i])
                    }
                    SpanDesign::PreSag(PreSagDesign::MidSpan(sag)) if periodic => {
                        DropperDesign::TargetHeight(pre_sag_height(catenary.span_length, sag, x))
                    }
                    SpanDesign::PreSag(PreSagDesign::MidSpan(sag)) => {
                        DropperDesign::TargetHeight(chord + pre_sag_height(length, sag, offset))
                    }
                };
                layout.droppers.push(DropperSite { position: x, design });
            }
            let pattern = span_pattern(catenary, positions);
            layout.sites.extend(pattern.iter().map(|e| PatternEntry {
                offset: x0 + e.offset,
                kind: match e.kind {
                    SupportKind::Dropper { index } => SupportKind::Dropper { index: first_dropper + index },
                    other => other,
                },
            }));
            start += length;
        }
        let end = if periodic { spans.len() as f64 * catenary.span_length } else { start };
        layout.support(catenary, end, &LineSpan::default());
        layout.sites.extend(span_pattern(catenary, &[]).iter().map(|e| PatternEntry { offset: end, kind: e.kind }));
        layout.length = end;
        layout
    }

    /// Adds the mast at x with the heights `span` gives its first support.
    fn support(&mut self, catenary: &Catenary, x: f64, span: &LineSpan) -> SupportSite {
        let h = span.contact_wire_height;
        let e = span.encumbrance.unwrap_or(catenary.encumbrance);
        let site = SupportSite { position: x, contact_wire_height: h, carrier_height: h + e - catenary.encumbrance };
        self.supports.push(site);
        site
    }

    /// The span's own design, or the line's.
    fn span_design<'a>(catenary: &'a Catenary, span: &'a LineSpan) -> SpanDesign<'a> {
        if let Some(lengths) = &span.unstretched_lengths {
            return SpanDesign::Lengths(lengths);
        }
        if let Some(sag) = span.pre_sag {
            return SpanDesign::PreSag(PreSagDesign::MidSpan(sag));
        }
        if let Some(table) = &span.pre_sag_at_droppers {
            return SpanDesign::PreSag(PreSagDesign::AtDroppers(table));
        }
        match (&catenary.droppers.unstretched_lengths, catenary.droppers.pre_sag_design()) {
            (_, Some(design)) => SpanDesign::PreSag(design),
            (Some(lengths), None) => SpanDesign::Lengths(lengths),
            (None, None) => unreachable!("validated: lengths or a pre-sag"),
        }
    }

    /// Whether the droppers' lengths are designed (from target heights) rather than given.
    pub fn designed(&self) -> bool {
        self.droppers.iter().all(|d| matches!(d.design, DropperDesign::TargetHeight(_)))
    }
}

/// A span's dropper design.
enum SpanDesign<'a> {
    Lengths(&'a [f64]),
    PreSag(PreSagDesign<'a>),
}
