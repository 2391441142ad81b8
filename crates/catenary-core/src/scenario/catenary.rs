//! `[catenary]`: wires, masts, droppers, steady arms. All quantities SI.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One wire, modelled as a pretensioned Euler–Bernoulli beam.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WireSpec {
    /// Mass per length rhoA (kg/m).
    #[schemars(extend("x-unit" = "kg/m", "exclusiveMinimum" = 0.0))]
    pub mass_per_length: f64,
    /// Bending stiffness EI (N m^2).
    #[schemars(extend("x-unit" = "N m^2"), range(min = 0.0))]
    pub bending_stiffness: f64,
    /// Axial tension T (N).
    #[schemars(extend("x-unit" = "N", "exclusiveMinimum" = 0.0))]
    pub tension: f64,
    /// Velocity-proportional damping beta (kg/(s m) = N s/m^2); with rhoA the mass-proportional
    /// Rayleigh coefficient alpha = beta / rhoA (1/s).
    #[schemars(extend("x-unit" = "kg/(s m)"), range(min = 0.0))]
    pub damping: f64,
    /// Stiffness-proportional (Rayleigh) damping coefficient beta_R (s): a damping force
    /// beta_R d/dt (EI w'''' - T w'') on the material rate. Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "s"), range(min = 0.0, max = 0.1))]
    pub stiffness_damping: f64,
}

impl WireSpec {
    /// The beam properties of the wire's elements.
    pub fn beam_section(&self) -> crate::element::beam::BeamSection {
        crate::element::beam::BeamSection {
            mass_per_length: self.mass_per_length,
            bending_stiffness: self.bending_stiffness,
            tension: self.tension,
            stiffness_damping: self.stiffness_damping,
        }
    }

    /// Transverse wave speed of the string part, sqrt(T / rhoA) (m/s).
    pub fn wave_speed(&self) -> f64 {
        (self.tension / self.mass_per_length).sqrt()
    }
}

/// Support of the carrier wire at every mast.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Masts {
    /// Vertical stiffness of the carrier-wire support (N/m).
    #[schemars(extend("x-unit" = "N/m", "exclusiveMinimum" = 0.0), range(max = 1.0e10))]
    pub stiffness: f64,
    /// Vertical damping of the carrier-wire support (N s/m). Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "N s/m"), range(min = 0.0, max = 1.0e6))]
    pub damping: f64,
}

/// How a dropper carries load.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DropperKind {
    /// Linear spring in tension and compression (the linearised model).
    TwoSided,
    /// Tension only: slack, carrying nothing, when compressed.
    OneSided,
    /// Its own stiffness in compression, `compression_stiffness` (the EN 50318:2018 form).
    Bilinear,
}

/// Droppers of one span (the same in every span).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Droppers {
    /// Positions along the span measured from the mast (m), strictly increasing, (n_droppers).
    #[schemars(extend("x-unit" = "m", "x-range" = "strictly increasing, each strictly between 0 and catenary.span_length"))]
    pub positions: Vec<f64>,
    /// Axial stiffness of one dropper (N/m), the same for all. Give this or `axial_rigidity`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "N/m", "exclusiveMinimum" = 0.0), range(max = 1.0e10))]
    pub stiffness: Option<f64>,
    /// Axial rigidity EA of the dropper (N): each dropper's stiffness is EA / its unstretched
    /// length. Give this or `stiffness`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "N", "exclusiveMinimum" = 0.0), range(max = 1.0e10))]
    pub axial_rigidity: Option<f64>,
    /// Tension-only, linear, or bilinear (another stiffness in compression).
    pub kind: DropperKind,
    /// Stiffness of a compressed dropper (N/m), `kind = "bilinear"` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "N/m", "x-range" = "catenary.droppers.kind = \"bilinear\" only"), range(min = 0.0, max = 1.0e10))]
    pub compression_stiffness: Option<f64>,
    /// Unstretched lengths (m), (n_droppers). Give these, `pre_sag` or `pre_sag_at_droppers`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "one per dropper, each 1e-3 ..= 2 × catenary.encumbrance"))]
    pub unstretched_lengths: Option<Vec<f64>>,
    /// Target contact-wire pre-sag at mid-span (m, positive downwards), parabolic along the span
    /// through zero at the masts; the unstretched lengths are computed from it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "-0.1 × catenary.encumbrance ..= 0.9 × catenary.encumbrance"))]
    pub pre_sag: Option<f64>,
    /// Target contact-wire pre-sag at each dropper (m, positive downwards), (n_droppers): a design
    /// table, typically zero at the first and last dropper; the unstretched lengths are computed
    /// from it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m", "x-range" = "one per dropper, each -0.1 ..= 0.9 × catenary.encumbrance"))]
    pub pre_sag_at_droppers: Option<Vec<f64>>,
    /// Mass per length of the dropper itself (kg/m); half of each dropper's mass is carried at
    /// each of its clamps. Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg/m"), range(min = 0.0, max = 10.0))]
    pub mass_per_length: f64,
    /// Clamp mass on the carrier wire at each dropper (kg).
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg"), range(min = 0.0))]
    pub clamp_mass_carrier: f64,
    /// Clamp mass on the contact wire at each dropper (kg).
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg"), range(min = 0.0))]
    pub clamp_mass_contact: f64,
}

impl Droppers {
    /// Axial stiffness (N/m) of a dropper of unstretched length `l0` (m).
    pub fn stiffness_at_length(&self, l0: f64) -> f64 {
        match (self.stiffness, self.axial_rigidity) {
            (Some(k), _) => k,
            (None, Some(ea)) => ea / l0,
            (None, None) => unreachable!("validated: stiffness or axial_rigidity"),
        }
    }

    /// A dropper's stiffness in compression over its stiffness in tension `kd` (1): `None` if it
    /// does not switch (two-sided, linear), 0 if it goes slack (one-sided).
    pub fn compression_ratio(&self, kd: f64) -> Option<f64> {
        match self.kind {
            DropperKind::TwoSided => None,
            DropperKind::OneSided => Some(0.0),
            DropperKind::Bilinear => Some(self.compression_stiffness.expect("validated: bilinear has it") / kd),
        }
    }

    /// The design target of the contact-wire pre-sag (m, positive downwards), if the lengths are
    /// designed rather than given.
    pub fn pre_sag_design(&self) -> Option<PreSagDesign<'_>> {
        match (self.pre_sag, &self.pre_sag_at_droppers) {
            (Some(mid_span), _) => Some(PreSagDesign::MidSpan(mid_span)),
            (None, Some(table)) => Some(PreSagDesign::AtDroppers(table)),
            (None, None) => None,
        }
    }
}

/// How the contact wire's design height is given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PreSagDesign<'a> {
    /// A parabola through zero at the masts with this pre-sag at mid-span (m, positive down).
    MidSpan(f64),
    /// One pre-sag per dropper (m, positive down).
    AtDroppers(&'a [f64]),
}

/// What a steady-arm spring carries in the static state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SteadyArmPreload {
    /// Unloaded at the contact wire's reference height (height 0).
    #[default]
    None,
    /// Preloaded so that the static state holds the contact wire at its design height (0) at the
    /// support: the force the designed line needs there (needs a pre-sag design).
    DesignHeight,
}

/// Steady arm (registration) at every mast: a mass on the contact wire (lumped, or a bar hinged at
/// the mast whose tip holds the wire), a vertical spring and damper to the mast.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SteadyArm {
    /// Lumped mass on the contact wire (kg); with an arm's moment of inertia J about its hinge and
    /// its length l this is J / l^2. Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg"), range(min = 0.0))]
    pub mass: f64,
    /// Length of a hinged arm, hinge to the contact wire (m); with it, the arm's own mass per
    /// length and clamp mass add inertia and weight (docs/theory.md section 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m"), range(min = 0.05, max = 10.0))]
    pub arm_length: Option<f64>,
    /// Mass per length of the hinged arm (kg/m); needs `arm_length`. Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg/m"), range(min = 0.0, max = 100.0))]
    pub arm_mass_per_length: f64,
    /// Clamp mass at the arm's tip, on the contact wire (kg); needs `arm_length`. Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg"), range(min = 0.0, max = 100.0))]
    pub arm_clamp_mass: f64,
    /// Vertical stiffness (N/m).
    #[schemars(extend("x-unit" = "N/m"), range(min = 0.0, max = 1.0e10))]
    pub stiffness: f64,
    /// Vertical damping (N s/m). Default 0.
    #[serde(default)]
    #[schemars(extend("x-unit" = "N s/m"), range(min = 0.0, max = 1.0e6))]
    pub damping: f64,
    /// The spring's static force: none at the reference height, or what holds the design height.
    #[serde(default)]
    pub preload: SteadyArmPreload,
}

impl SteadyArm {
    /// Mass the contact wire moves with at the support (kg): the lumped mass and, for an arm of
    /// length l hinged at the mast, mass per length mu and tip clamp m_c, its moment of inertia
    /// over l^2 (the tip's vertical velocity w' turns it at w' / l): `mu l / 3 + m_c`.
    pub fn inertial_mass(&self) -> f64 {
        self.mass + self.arm_length.map_or(0.0, |l| self.arm_mass_per_length * l / 3.0 + self.arm_clamp_mass)
    }

    /// Mass whose weight the contact wire carries at the support (kg): the lumped mass and the
    /// arm's moment of weight about its hinge over l, `mu l / 2 + m_c` (the hinge takes the rest).
    pub fn supported_mass(&self) -> f64 {
        self.mass + self.arm_length.map_or(0.0, |l| self.arm_mass_per_length * l / 2.0 + self.arm_clamp_mass)
    }
}

/// The catenary: identical spans between masts (`spans` of them in the resting frame, an endless
/// periodic line in the moving frame), or the spans of a `line`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Catenary {
    /// Distance between masts (m).
    #[schemars(extend("x-unit" = "m"), range(min = 1.0, max = 1000.0))]
    pub span_length: f64,
    /// Number of spans of the simulated section (resting frame only; the moving frame's line is
    /// endless and periodic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "1"), range(min = 1, max = 10000))]
    pub spans: Option<usize>,
    /// System height at the supports: carrier-wire support above the contact wire's reference
    /// height (m).
    #[schemars(extend("x-unit" = "m"), range(min = 0.05, max = 10.0))]
    pub encumbrance: f64,
    pub carrier_wire: WireSpec,
    pub contact_wire: WireSpec,
    pub masts: Masts,
    pub droppers: Droppers,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steady_arm: Option<SteadyArm>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub irregularity: Option<super::irregularity::Irregularity>,
    /// A stitch wire at every interior support (both frames; in the moving frame on identical
    /// spans, not yet on a `line`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stitch_wire: Option<super::stitch::StitchWire>,
    /// Spans that differ from each other, in place of `spans` identical ones (both frames).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<super::line::Line>,
    /// Tension sections in line order, each with its own wires between its anchors, overlapping
    /// where the pantograph passes from one contact wire to the next, in place of `spans` or
    /// `line` (resting frame).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-range" = "2 ..= 100 sections; resting frame"))]
    pub tension_sections: Option<Vec<super::tension_sections::TensionSection>>,
}

impl Catenary {
    /// Spans of the resting-frame section (validated to be present there).
    pub fn section_spans(&self) -> usize {
        if let Some(sections) = &self.tension_sections {
            return sections.iter().map(|t| t.spans.len()).sum();
        }
        match &self.line {
            Some(line) => line.spans.len(),
            None => self.spans.expect("resting-frame scenarios are validated to give catenary.spans or a line"),
        }
    }

    /// Length of the simulated resting-frame section, or of the line (m): with tension sections,
    /// to the last one's end.
    pub fn length(&self) -> f64 {
        if let Some(sections) = &self.tension_sections {
            return sections.iter().map(|t| t.end(self.span_length)).fold(0.0, f64::max);
        }
        match &self.line {
            Some(line) => line.spans.iter().map(|s| s.length.unwrap_or(self.span_length)).sum(),
            None => self.span_length * self.section_spans() as f64,
        }
    }

    /// Each distinct span's length (m) and dropper positions (m from its first mast): the
    /// repeated span, or every span of the line.
    pub fn span_geometry(&self) -> Vec<(f64, &[f64])> {
        match &self.line {
            Some(line) => line
                .spans
                .iter()
                .map(|s| {
                    let positions = s.dropper_positions.as_deref().unwrap_or(&self.droppers.positions);
                    (s.length.unwrap_or(self.span_length), positions)
                })
                .collect(),
            None => vec![(self.span_length, self.droppers.positions.as_slice())],
        }
    }

    /// Smallest distance between neighbouring droppers, or a dropper and a mast, across the
    /// periodic span or within each span of a line (m).
    pub fn smallest_dropper_spacing(&self) -> f64 {
        let periodic = self.line.is_none();
        let mut smallest = f64::INFINITY;
        for (length, p) in self.span_geometry() {
            let mut points = vec![0.0];
            points.extend_from_slice(p);
            points.push(length);
            smallest = points.windows(2).map(|w| w[1] - w[0]).fold(smallest, f64::min);
            // Across a periodic line's mast: the last dropper of one span to the first of the next.
            if periodic && !p.is_empty() {
                smallest = smallest.min(p[0] + (length - p[p.len() - 1]));
            }
        }
        smallest
    }

    /// The slowest transverse wave speed of the two wires (m/s).
    pub fn lowest_wave_speed(&self) -> f64 {
        self.carrier_wire.wave_speed().min(self.contact_wire.wave_speed())
    }
}
