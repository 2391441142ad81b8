//! The compiled moving-frame model: the domain's mesh and beam matrices with their sponges, the
//! periodic statics, the support pattern of a span, the constant two-wire factorisation and the
//! load's path; no scenario inside.

use super::far_field::FarField;
use super::hard_spots::HardSpots;
use super::line_statics::LineStatics;
use super::pantographs::PantographGroup;
use super::stitch::MovingStitch;
use super::travelling::Travelling;
use crate::divergence::PhysicalBounds;
use crate::error::ModelError;
use crate::integrate::BeamProducts;
use crate::irregularity::HeightDeviation;
use crate::layout::LineLayout;
use crate::linalg::{BandedMatrix, BlockTridiagonal, WireLu};
use crate::mesh::{Mesh, SparseVector, Wire};
use crate::pantograph::PantographModel;
use crate::scenario::{Catenary, EndCondition, Scenario};
use crate::stepping::{LoadPath, Stepping};
use crate::supports::{pattern_with_dropper_masses, with_dropper_masses, PatternEntry};

/// The entry of the sorted `points` nearest x.
fn nearest(points: &[f64], x: f64) -> f64 {
    let k = points.partition_point(|&m| m < x);
    let after = points.get(k).copied().unwrap_or(f64::INFINITY);
    let before = k.checked_sub(1).map_or(f64::NEG_INFINITY, |j| points[j]);
    if after - x < x - before {
        after
    } else {
        before
    }
}

/// Everything fixed during a moving-frame run.
#[derive(Clone, Debug)]
pub struct MovingModel {
    /// Uniform mesh over the domain (zeta, m).
    pub(crate) mesh: Mesh,
    /// The leading pantograph's position zeta_p (m) = the load's line position at t = 0.
    pub(crate) pantograph: f64,
    /// Every pantograph's fixed point and contact vector, and which the model simulates.
    pub(crate) pantographs: PantographGroup,
    /// Mass, damping (wire + sponge + gyroscopic) and stiffness (beams) matrices; constrained
    /// rows identity (M, K) or zero (C).
    pub(crate) mass: BandedMatrix,
    pub(crate) damping: BandedMatrix,
    pub(crate) stiffness: BandedMatrix,
    pub(crate) constrained: Vec<usize>,
    pub(crate) statics: LineStatics,
    pub(crate) stepping: Stepping,
    pub(crate) load: LoadPath,
    /// The span length L (m) of a periodic line (`None`: a `[catenary.line]`), and the support
    /// pattern of one span (of the whole line), ordered by position.
    pub(crate) period: Option<f64>,
    pub(crate) pattern: Vec<PatternEntry>,
    /// Positions of the droppers within a span (along the line) (m).
    pub(crate) dropper_positions: Vec<f64>,
    /// The masts' line positions (m), for a line; empty for the periodic line.
    pub(crate) mast_positions: Vec<f64>,
    /// Span length L (m): the periodic line's, or the line's default span.
    pub(crate) span_length: f64,
    /// The stitch wire's length (m; 0 without one).
    pub(crate) stitch_length: f64,
    /// Dropper stiffness kd per dropper of a span (N/m), and whether droppers carry tension only.
    pub(crate) dropper_stiffness: Vec<f64>,
    pub(crate) compression_ratio: Vec<Option<f64>>,
    /// Length over which supports fade in and out at the domain ends (m), and the domain's
    /// length (m).
    pub(crate) fade_length: f64,
    /// Length at each end without supports (m).
    pub(crate) bare_length: f64,
    pub(crate) domain_length: f64,
    /// M + gamma dt C + beta dt^2 K without supports, in node blocks ([`crate::linalg::BlockLu`]).
    pub(crate) effective_base: BlockTridiagonal,
    /// Its constant factorisation, the wires being uncoupled without their supports
    /// ([`super::low_rank`]); `None` if they are not.
    pub(crate) wire_factors: Option<WireLu>,
    /// The step's M, C, K products (compact where the matrices allow).
    pub(crate) products: BeamProducts,
    /// The designs of the pantographs the model integrates, in the order of `pantographs.chained`
    /// (none without a `[pantograph]`, or with only an external one).
    pub(crate) pantograph_model: Vec<PantographModel>,
    /// What a physically sound step stays within.
    pub(crate) bounds: PhysicalBounds,
    /// The contact wire's height deviation along the line positions the run covers, if any.
    pub(crate) irregularity: Option<HeightDeviation>,
    /// The line's hard spots: masses that travel, and their static sags.
    pub(crate) hard_spots: HardSpots,
    /// The line's stitch wire and the slots its copies travel in, if it has one.
    pub(crate) stitch: Option<MovingStitch>,
    /// The condensed line beyond each end, when the ends are far-field ones.
    pub(crate) far_field: Option<FarField>,
}

impl MovingModel {
    /// The domain's mesh, covering the pantographs ([`Scenario::moving_domain`]): uniform, or
    /// with coarser elements in the sponges (`moving_frame.sponge_element_length`).
    pub fn mesh_for(scenario: &Scenario) -> Mesh {
        super::domain_mesh::mesh_and_lengths(scenario).0
    }

    pub fn build(scenario: &Scenario) -> Result<Self, ModelError> {
        let cat = &scenario.catenary;
        crate::stitch::stitch_on_repeated_line_not_yet(scenario)?;
        let spec = scenario.moving_frame.expect("validated: moving frame has its table");
        let domain = scenario.moving_domain().expect("validated: moving frame has its table");
        let pantograph = scenario.load.start_position;
        let (mesh, element_lengths) = super::domain_mesh::mesh_and_lengths(scenario);
        let [mut mass, mut damping, mut stiffness] =
            super::domain_mesh::beam_matrices(scenario, &mesh, &element_lengths);
        let constrained = Self::clamped_ends(&mesh, spec.end_condition);
        for &d in &constrained {
            mass.constrain(d, 1.0);
            damping.constrain(d, 0.0);
            stiffness.constrain(d, 1.0);
        }
        let statics = LineStatics::solve(cat, scenario.mesh.target_element_length, scenario.load.gravity)?;
        let stepping = Stepping::of(scenario);
        let (cm, cc, ck) = stepping.scheme.effective_coefficients(stepping.time_step);
        let mut effective_base = mass.clone();
        effective_base.set_linear_combination(&[(cm, &mass), (cc, &damping), (ck, &stiffness)]);
        // Elements join adjacent nodes only: the band is block tridiagonal by construction.
        let effective_base =
            BlockTridiagonal::from_banded(&effective_base).expect("catenary matrices are block tridiagonal");
        let wire_factors = WireLu::factor(&effective_base)
            .map_err(|source| ModelError::Factor { matrix: "effective matrix without supports", source })?;
        let products = BeamProducts::new(&mass, &damping, &stiffness);
        let (pantographs, pantograph_model, load) = PantographGroup::compile(scenario, &mesh)?;
        let compression_ratio = statics.stiffness.iter().map(|&k| cat.droppers.compression_ratio(k)).collect();
        let (irregularity, hard_spots) = Self::irregularities(scenario, &mesh)?;
        let (pattern, dropper_positions, mast_positions) = Self::supports(cat, &statics);
        let (stitch, pattern) = Self::stitch(scenario, mesh.dof_count(), pattern);
        let mut model = MovingModel {
            far_field: None,
            stitch,
            hard_spots,
            irregularity,
            bounds: PhysicalBounds::new(scenario, &statics.force),
            pantograph_model,
            mesh,
            pantograph,
            pantographs,
            mass,
            damping,
            stiffness,
            constrained,
            stepping,
            load,
            period: statics.period,
            span_length: cat.span_length,
            stitch_length: cat.stitch_wire.map_or(0.0, |w| w.length),
            pattern,
            dropper_positions,
            mast_positions,
            dropper_stiffness: statics.stiffness.clone(),
            statics,
            compression_ratio,
            fade_length: spec.fade_length,
            bare_length: spec.bare_length,
            domain_length: domain.length(),
            effective_base,
            wire_factors,
            products,
        };
        model.far_field = super::condensed_line::for_scenario(&model, scenario)?;
        Ok(model)
    }

    /// The periodic line's stitch wire in slots enough for the domain (a stitch wire's couplings
    /// span its length beyond its support's span: three more than the spans in the domain).
    /// Returns it and the support `pattern` with its ties (and the droppers' upper clamps on it).
    fn stitch(
        scenario: &Scenario,
        wire_dofs: usize,
        pattern: Vec<PatternEntry>,
    ) -> (Option<MovingStitch>, Vec<PatternEntry>) {
        let cat = &scenario.catenary;
        if cat.stitch_wire.is_none() {
            return (None, pattern);
        }
        let domain = scenario.moving_domain().expect("validated: moving frame has its table");
        // A periodic line's stitch wire from a five-span section; a line's from the line.
        let section = match &cat.line {
            Some(_) => cat.clone(),
            None => Catenary { spans: Some(5), ..cat.clone() },
        };
        let mesh = crate::resting::RestingModel::section_mesh(&section, scenario.mesh.target_element_length);
        let masts: Vec<(f64, f64)> = LineLayout::of(&section).supports.iter().map(|s| (s.position, 0.0)).collect();
        let slots = HardSpots::most_within(&masts, domain.length()) + 3;
        let mut stitch = MovingStitch::build(cat, &section, &mesh, wire_dofs, slots).expect("a stitch wire");
        let pattern = stitch.adapt_pattern(pattern);
        (Some(stitch), pattern)
    }

    /// The stitch-wire slots' part of the low-rank solver's constant matrix.
    pub(crate) fn stitch_block(&self) -> Option<super::low_rank::StitchBlock> {
        let st = self.stitch.as_ref()?;
        let (cm, _, ck) = self.stepping.scheme.effective_coefficients(self.stepping.time_step);
        let length = self.stitch_length;
        let blocks = st.blocks(cm, ck).expect("a string with positive lumped masses factors");
        Some(super::low_rank::StitchBlock {
            wire_dofs: st.wire_dofs,
            nodes: st.nodes,
            slots: st.slots,
            layouts: blocks.into_iter().zip(&st.layouts).map(|((lu, inv), l)| (lu, inv, l.mass.len())).collect(),
            slot_layout: vec![0; st.slots],
            length,
            reach_nodes: (length / self.mesh.min_element_length()).ceil() as usize + 2,
        })
    }

    /// The DOFs held at zero at the domain's ends: both wires' displacements, and their rotations
    /// when clamped; none at far-field ends.
    fn clamped_ends(mesh: &Mesh, end: EndCondition) -> Vec<usize> {
        let mut constrained = Vec::new();
        let ends = if end == EndCondition::FarField { vec![] } else { vec![0, mesh.node_count() - 1] };
        for node in ends {
            for wire in Wire::BOTH {
                let d = mesh.displacement_dof(node, wire);
                constrained.push(d);
                if end == EndCondition::Clamped {
                    constrained.push(d + 1);
                }
            }
        }
        constrained
    }

    /// The supports that travel (a span's pattern, or the whole line's), the droppers' positions
    /// (in the span, or along the line) and the masts' line positions (a line's only), in m.
    fn supports(cat: &Catenary, statics: &LineStatics) -> (Vec<PatternEntry>, Vec<f64>, Vec<f64>) {
        match &cat.line {
            None => {
                (pattern_with_dropper_masses(cat, &statics.unstretched_length), cat.droppers.positions.clone(), vec![])
            }
            Some(line) => {
                let layout = LineLayout::of(cat);
                // A repeated line's last support is the next copy's first: placed once.
                let sites = layout.sites.iter().filter(|e| !line.repeat || e.offset < layout.length).copied().collect();
                (
                    with_dropper_masses(cat, sites, &statics.unstretched_length),
                    layout.droppers.iter().map(|d| d.position).collect(),
                    layout.supports.iter().map(|s| s.position).collect(),
                )
            }
        }
    }

    /// The contact wire's height deviation over the line positions the domain passes during the
    /// run, and the line's hard spots.
    fn irregularities(scenario: &Scenario, mesh: &Mesh) -> Result<(Option<HeightDeviation>, HardSpots), ModelError> {
        let cat = &scenario.catenary;
        let covered = (mesh.start(), mesh.end() + scenario.load.speed * scenario.integrator.duration);
        let irregularity = cat.irregularity.as_ref().and_then(|irr| HeightDeviation::compile(irr, covered));
        let hard_spots = HardSpots::build(cat, scenario.mesh.target_element_length, scenario.load.gravity)?;
        Ok((irregularity, hard_spots))
    }

    /// The wires' DOFs, then the stitch-wire slots' nodes.
    pub fn dof_count(&self) -> usize {
        self.mesh.dof_count() + self.stitch.as_ref().map_or(0, |s| s.dof_count())
    }
    /// The domain's mesh (zeta, m).
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    /// The beam matrices of the domain (constrained rows identity in M and K, zero in C).
    pub fn mass(&self) -> &BandedMatrix {
        &self.mass
    }
    pub fn damping(&self) -> &BandedMatrix {
        &self.damping
    }
    pub fn stiffness(&self) -> &BandedMatrix {
        &self.stiffness
    }
    /// The DOFs held at zero at the domain ends.
    pub fn constrained(&self) -> &[usize] {
        &self.constrained
    }
    /// The static sag of the endless periodic line, or of the whole line.
    pub fn statics(&self) -> &LineStatics {
        &self.statics
    }
    /// Time step dt (s).
    pub fn time_step(&self) -> f64 {
        self.stepping.time_step
    }
    /// Train speed v (m/s).
    pub fn speed(&self) -> f64 {
        self.load.speed
    }

    /// Distinct node blocks of the compact M, C, K products (None: band products).
    pub fn distinct_product_nodes(&self) -> Option<[usize; 3]> {
        self.products.distinct_nodes()
    }

    /// The constant two-wire factorisation of the effective matrix without supports.
    pub fn wire_factors(&self) -> Option<&WireLu> {
        self.wire_factors.as_ref()
    }

    /// Displacement vector of the contact wire where a prescribed force acts: the load point, or
    /// the external pantograph's fixed point.
    pub fn contact_point(&self) -> &SparseVector {
        self.pantographs.driven_point()
    }

    /// The pantographs' fixed points and which of them the model simulates.
    pub fn pantographs(&self) -> &PantographGroup {
        &self.pantographs
    }

    /// Line position of pantograph `j` (0: the leading one; the load point without pantographs)
    /// at time t (m).
    pub fn pantograph_position(&self, j: usize, t: f64) -> f64 {
        self.pantographs.positions[j] + self.load.speed * t
    }

    /// The contact wire's height deviation at line position x: (m, 1, 1/m); zero without one.
    #[inline]
    pub fn deviation(&self, x: f64) -> (f64, f64, f64) {
        let (d, s, c) = self.irregularity.as_ref().map_or((0.0, 0.0, 0.0), |d| d.at(x));
        let (hd, hs, hc) = self.hard_spots.sag(x);
        (d + hd, s + hs, c + hc)
    }

    /// The contact wire's static height at line position x (m): the static sag and any
    /// irregularity.
    #[inline]
    pub fn static_contact_height(&self, x: f64) -> f64 {
        self.statics.displacement(Wire::Contact, x) + self.deviation(x).0
    }

    /// The mast nearest line position x (m).
    pub fn nearest_mast(&self, x: f64) -> f64 {
        match (self.period, self.mast_positions.is_empty()) {
            (Some(l), true) => (x / l).round() * l,
            // A repeated line: its masts in the period x lies in (the period's last is the next's first).
            (Some(l), false) => {
                let base = (x / l).floor() * l;
                base + nearest(&self.mast_positions, x - base)
            }
            (None, _) => nearest(&self.mast_positions, x),
        }
    }

    /// Line position of the pantograph at time t (m).
    pub fn load_position(&self, t: f64) -> f64 {
        self.pantograph + self.load.speed * t
    }

    /// The travelling supports of this model, none yet in the domain (buffers sized for the most
    /// there can be).
    pub(crate) fn travelling(&self) -> Travelling {
        // Far-field ends carry the supports beyond them at full strength: none fade.
        let fade = if self.far_field.is_some() { 0.0 } else { self.fade_length };
        let mut supports = self.travelling_over(self.domain_length, fade, self.constrained.clone());
        supports.bare_length = self.bare_length;
        supports.far_field = self.far_field.clone();
        supports
    }

    /// The supports on a stretch of `length` (m), fading over `fade` (m), without the DOFs
    /// `constrained`.
    pub(crate) fn travelling_over(&self, length: f64, fade: f64, constrained: Vec<usize>) -> Travelling {
        Travelling::new(
            self.pattern.clone(),
            self.period,
            self.load.speed,
            fade,
            length,
            self.statics.linear_force.clone(),
            self.statics.force.clone(),
            self.statics.slack.clone(),
            self.dropper_stiffness.clone(),
            self.compression_ratio.clone(),
            constrained,
            self.hard_spots.spots.clone(),
            self.hard_spots.dropper_force_change.clone(),
        )
        .with_stitch(self.stitch.clone())
    }

    pub(crate) fn zero_constrained(&self, f: &mut [f64]) {
        for &d in &self.constrained {
            f[d] = 0.0;
        }
    }
}
