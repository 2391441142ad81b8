//! The compiled resting-frame model: the section's structure, its statics, the droppers, the
//! effective matrix with every dropper taut, and the load's path; no scenario inside.

use super::effective::EffectiveMatrix;
use super::sections::{self, TensionSections};
use crate::assemble::Structure;
use crate::divergence::PhysicalBounds;
use crate::dropper::Dropper;
use crate::error::ModelError;
use crate::integrate::BeamProducts;
use crate::irregularity::HeightDeviation;
use crate::linalg::BandedMatrix;
use crate::mesh::SparseVector;
use crate::mesh::{Mesh, Wire};
use crate::pantograph::PantographModel;
use crate::scenario::Scenario;
use crate::statics::{static_line, StaticSolution};
use crate::stepping::{LoadPath, Stepping};

/// Everything fixed during a resting-frame run.
#[derive(Clone, Debug)]
pub struct RestingModel {
    pub(crate) structure: Structure,
    pub(crate) statics: StaticSolution,
    pub(crate) droppers: Vec<Dropper>,
    pub(crate) stepping: Stepping,
    pub(crate) load: LoadPath,
    /// Each pantograph's distance behind the leading one (m), leading first (none without one).
    pub(crate) pantograph_distances: Vec<f64>,
    /// Effective matrix `cm M + cc C + ck K` with every dropper taut.
    pub(crate) effective: EffectiveMatrix,
    /// Each pantograph's design, leading first (none: a force is prescribed).
    pub(crate) pantograph: Vec<PantographModel>,
    /// The step's M, C, K products (compact where the matrices allow).
    pub(crate) products: BeamProducts,
    /// What a physically sound step stays within.
    pub(crate) bounds: PhysicalBounds,
    /// The contact wire's height deviation along the section, if the line has one.
    pub(crate) irregularity: Option<HeightDeviation>,
    /// The tension sections' placements (none: one section, the whole structure).
    pub(crate) sections: TensionSections,
}

impl RestingModel {
    /// The section's mesh: nodes at every mast and dropper, elements near the target length.
    pub fn mesh_for(scenario: &Scenario) -> Mesh {
        let (cat, h) = (&scenario.catenary, scenario.mesh.target_element_length);
        match &cat.tension_sections {
            None => Self::section_mesh(cat, h),
            // The sections' meshes stacked (their node count is what sizes the model).
            Some(list) => {
                Mesh { nodes: list.iter().flat_map(|t| Self::section_mesh(&t.as_catenary(cat), h).nodes).collect() }
            }
        }
    }

    /// The mesh of `catenary`'s section (its `spans` or `line`), nodes at every mast and dropper, elements
    /// no longer than `element_length` (m): also the auxiliary sections of the moving frame.
    pub fn section_mesh(cat: &crate::scenario::Catenary, element_length: f64) -> Mesh {
        let layout = crate::layout::LineLayout::of(cat);
        let mut required: Vec<f64> = layout.supports.iter().map(|s| s.position).collect();
        required.extend(layout.droppers.iter().map(|d| d.position));
        // The stitch wires' clamps at the interior supports: the messenger's kinks there.
        if let Some(stitch) = &cat.stitch_wire {
            let interior = &layout.supports[1..layout.supports.len().saturating_sub(1).max(1)];
            required.extend(
                interior.iter().flat_map(|s| [s.position - 0.5 * stitch.length, s.position + 0.5 * stitch.length]),
            );
        }
        Mesh::with_required_nodes(0.0, layout.length, &required, element_length)
    }

    /// Builds mesh, matrices and the static equilibrium from a validated scenario.
    pub fn build(scenario: &Scenario) -> Result<Self, ModelError> {
        let cat = &scenario.catenary;
        let h = scenario.mesh.target_element_length;
        let (structure, statics, sections) = match &cat.tension_sections {
            Some(list) => sections::build(cat, list, h, scenario.load.gravity)?,
            None => {
                let (structure, _, statics) = static_line(cat, Self::section_mesh(cat, h), scenario.load.gravity)?;
                (structure, statics, TensionSections::default())
            }
        };
        let droppers: Vec<Dropper> = structure
            .droppers
            .iter()
            .enumerate()
            .map(|(i, d)| Dropper {
                elongation: d.elongation,
                stiffness: statics.dropper_stiffness[i],
                linear_static_force: statics.dropper_linear_force[i],
                static_force: statics.dropper_force[i],
                compression_ratio: cat.droppers.compression_ratio(statics.dropper_stiffness[i]),
            })
            .collect();
        let stepping = Stepping::of(scenario);
        let (cm, cc, ck) = stepping.scheme.effective_coefficients(stepping.time_step);
        let mut band = structure.mass.clone();
        band.set_linear_combination(&[(cm, &structure.mass), (cc, &structure.damping), (ck, &structure.stiffness)]);
        let effective = EffectiveMatrix::all_taut(&structure, band, &droppers, (cm, ck));
        let pantograph_distances = scenario.pantograph.as_ref().map_or_else(Vec::new, |p| p.distances());
        let pantograph = PantographModel::for_scenario(scenario, 0..pantograph_distances.len())?;
        let products = BeamProducts::new(&structure.mass, &structure.damping, &structure.stiffness);
        let irregularity = cat.irregularity.as_ref().and_then(|irr| HeightDeviation::compile(irr, (0.0, cat.length())));
        Ok(RestingModel {
            sections,
            irregularity,
            bounds: PhysicalBounds::new(scenario, &statics.dropper_force),
            products,
            pantograph,
            pantograph_distances,
            load: LoadPath::of(scenario),
            stepping,
            structure,
            statics,
            droppers,
            effective,
        })
    }

    /// Unknowns of the dynamics: the wires' DOFs, then the stitch wires' nodes.
    pub fn dof_count(&self) -> usize {
        self.structure.static_size()
    }
    pub fn mesh(&self) -> &Mesh {
        &self.structure.mesh
    }
    /// The section's assembled linear structure.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }
    /// The static equilibrium the dynamics are taken about.
    pub fn statics(&self) -> &StaticSolution {
        &self.statics
    }
    /// Every dropper of the section, in order of position.
    pub fn droppers(&self) -> &[Dropper] {
        &self.droppers
    }
    /// What a physically sound step stays within.
    pub fn bounds(&self) -> &PhysicalBounds {
        &self.bounds
    }
    /// The leading pantograph's design, when the scenario has one.
    pub fn pantograph(&self) -> Option<&PantographModel> {
        self.pantograph.first()
    }
    /// Each pantograph's design, leading first.
    pub fn pantographs(&self) -> &[PantographModel] {
        &self.pantograph
    }
    /// Time step dt (s).
    pub fn time_step(&self) -> f64 {
        self.stepping.time_step
    }

    /// Load position at time t (m).
    pub fn load_position(&self, t: f64) -> f64 {
        self.load.position(t)
    }

    /// Position of pantograph `j` (0: the leading one) at time t (m).
    pub fn pantograph_position(&self, j: usize, t: f64) -> f64 {
        self.load_position(t) - self.pantograph_distances.get(j).copied().unwrap_or(0.0)
    }

    /// Contact point at x (m) from element `hint`: load vector, static contact-wire height (m;
    /// the sag and any irregularity) and the element found.
    pub(crate) fn contact_point(&self, x: f64, hint: usize) -> (SparseVector, f64, usize) {
        let loc = self.mesh().locate_from(hint, x);
        let g = self.mesh().displacement_at(loc, Wire::Contact);
        (g, g.dot(&self.statics.displacement) + self.deviation(x).0, loc.element)
    }

    /// Contacts per pantograph: one, or two on a line of tension sections (both wires of an
    /// overlap).
    pub(crate) fn wires_per_pantograph(&self) -> usize {
        if self.sections.sections.is_empty() {
            1
        } else {
            2
        }
    }

    /// Places every pantograph's contacts at time t in `contacts` (load vectors, static heights,
    /// presence), `hints` holding each contact's element search hint.
    pub(crate) fn place_contacts(
        &self,
        t: f64,
        contacts: &mut crate::pantograph::contact::Contacts,
        hints: &mut [usize],
    ) {
        let wires = self.wires_per_pantograph();
        for j in 0..self.pantograph.len() {
            let x = self.pantograph_position(j, t);
            if wires == 1 {
                let (g, height, e) = self.contact_point(x, hints[j]);
                (contacts.points[j], contacts.static_height[j], hints[j]) = (g, height, e);
                continue;
            }
            for w in 0..wires {
                contacts.present[wires * j + w] = false;
            }
            for (w, (k, u)) in self.sections.at(x).take(wires).enumerate() {
                let c = wires * j + w;
                let (g, e) = sections::contact_vector(self.mesh(), u, hints[c]);
                let height = self.sections.sections[k].anchor_height + g.dot(&self.statics.displacement);
                (contacts.points[c], contacts.static_height[c], contacts.present[c], hints[c]) = (g, height, true, e);
            }
        }
    }

    /// Where the contact wire a head at line position x meets lies in the mesh, and its section's
    /// anchor height (m): x itself and 0 on one section; on tension sections the lowest wire
    /// there, statics and displacement `u` included (its unfolded coordinate).
    pub(crate) fn observed_wire(&self, x: f64, u: &[f64]) -> (f64, f64) {
        let height = |k: usize, at: f64| {
            let g = self.mesh().displacement_at(self.mesh().locate(at), Wire::Contact);
            self.sections.sections[k].anchor_height + g.dot(&self.statics.displacement) + g.dot(u)
        };
        self.sections
            .at(x)
            .map(|(k, at)| (height(k, at), at, self.sections.sections[k].anchor_height))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or((x, 0.0), |(_, at, anchor)| (at, anchor))
    }

    /// The tension sections' placements (empty on a line of one section).
    pub fn tension_sections(&self) -> &TensionSections {
        &self.sections
    }

    /// The contact wire's height deviation at line position x: (m, 1, 1/m); zero without one.
    #[inline]
    pub fn deviation(&self, x: f64) -> (f64, f64, f64) {
        self.irregularity.as_ref().map_or((0.0, 0.0, 0.0), |d| d.at(x))
    }

    pub(crate) fn subtract_slack_droppers(&self, slack: &[bool], out: &mut BandedMatrix) {
        let (_, _, ck) = self.stepping.scheme.effective_coefficients(self.stepping.time_step);
        for (d, _) in self.droppers.iter().zip(slack).filter(|(_, &s)| s) {
            let g = &d.elongation;
            out.add_outer(g.dofs(), g.coefs(), g.dofs(), g.coefs(), -ck * (d.stiffness - d.stiffness_in(true)));
        }
    }

    /// Stiffness of the dynamic system for a slack set (allocates; for analysis and tests): the
    /// wires' band, without the stitch wires and the droppers hanging from them.
    pub fn stiffness_with_droppers(&self, slack: &[bool]) -> BandedMatrix {
        let mut k = self.structure.stiffness.clone();
        let n = self.structure.dof_count();
        for (d, &s) in self.droppers.iter().zip(slack).filter(|(d, _)| d.elongation.dofs().iter().all(|&k| k < n)) {
            let g = &d.elongation;
            if d.stiffness_in(s) > 0.0 {
                k.add_outer(g.dofs(), g.coefs(), g.dofs(), g.coefs(), d.stiffness_in(s));
            }
        }
        k
    }

    /// The load vector of a force (N) at the load point at time t, as a sparse vector (N).
    pub(crate) fn load_vector(&self, t: f64, hint: usize, force: f64) -> (SparseVector, usize) {
        let x = self.load_position(t);
        let loc = self.mesh().locate_from(hint, x);
        let mut g = self.mesh().displacement_at(loc, Wire::Contact);
        for c in &mut g.coef[..g.len] {
            *c *= force;
        }
        (g, loc.element)
    }
}
