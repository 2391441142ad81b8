//! The train's pantographs in the moving frame: each at its own fixed point zeta_j of the domain
//! (the leading one at the load's start position, the others one spacing behind each other), the
//! ones the model integrates (lumped-mass chains in penalty contact) and the one, if any, whose
//! contact force is set from outside each step (a HiL rig's or a co-simulation's pantograph).

use crate::error::ModelError;
use crate::mesh::{Mesh, SparseVector, Wire};
use crate::pantograph::PantographModel;
use crate::scenario::Scenario;
use crate::stepping::LoadPath;

/// Where the pantographs sit in the domain and which of them the model simulates.
#[derive(Clone, Debug)]
pub struct PantographGroup {
    /// zeta_j of each pantograph, leading first (m; the line position at t = 0); the load point
    /// alone without a `[pantograph]`.
    pub(crate) positions: Vec<f64>,
    /// The contact wire's displacement vector at each of them.
    pub(crate) points: Vec<SparseVector>,
    /// The point a prescribed force acts on (`set_contact_force`): the external pantograph's, or
    /// the load point without a `[pantograph]` (index into `positions`).
    pub(crate) driven: usize,
    /// The pantographs the model integrates, in order (indices into `positions`).
    pub(crate) chained: Vec<usize>,
}

impl PantographGroup {
    /// The group, the designs of the pantographs the model integrates (in the order of
    /// `chained`) and the load's path, whose initial force is the external pantograph's uplift (it
    /// presses with it at rest, like the simulated ones).
    pub(crate) fn compile(
        scenario: &Scenario,
        mesh: &Mesh,
    ) -> Result<(Self, Vec<PantographModel>, LoadPath), ModelError> {
        let group = Self::of(scenario, mesh);
        let models = PantographModel::for_scenario(scenario, group.chained.iter().copied())?;
        let mut load = LoadPath::of(scenario);
        if let Some((p, r)) = scenario.pantograph.as_ref().and_then(|p| Some(p).zip(p.external)) {
            load.initial_force = p.design(r).total_uplift(scenario.load.speed);
        }
        Ok((group, models, load))
    }

    fn of(scenario: &Scenario, mesh: &Mesh) -> Self {
        let positions = scenario.pantograph_positions();
        let points = positions.iter().map(|&x| mesh.displacement_at(mesh.locate(x), Wire::Contact)).collect();
        let (chained, driven) = match &scenario.pantograph {
            None => (vec![], 0),
            Some(p) => match p.external {
                Some(r) => ((0..positions.len()).filter(|&j| j != r).collect(), r),
                None => ((0..positions.len()).collect(), 0),
            },
        };
        PantographGroup { positions, points, driven, chained }
    }

    /// Whether a prescribed force acts at `driven`: no `[pantograph]`, or an external one (a
    /// point the model does not integrate a chain for).
    pub(crate) fn force_driven(&self) -> bool {
        self.chained.len() < self.positions.len()
    }

    /// The contact wire's displacement vector where the prescribed force acts.
    pub fn driven_point(&self) -> &SparseVector {
        &self.points[self.driven]
    }

    /// Which pantograph a prescribed force drives (0 without a `[pantograph]`).
    pub fn driven(&self) -> usize {
        self.driven
    }

    /// zeta_j of each pantograph, leading first (m).
    pub fn positions(&self) -> &[f64] {
        &self.positions
    }

    /// The pantographs the model integrates (indices, leading first).
    pub fn chained(&self) -> &[usize] {
        &self.chained
    }

    /// Writes the contact force (N) and head displacement (m) of every pantograph: a chained one's
    /// from its state (`chain_force`, `chain_head`, in the order of `chained`), the externally
    /// driven one's as the prescribed force (its head is not known here: NaN).
    pub(crate) fn observe(
        &self,
        prescribed_force: f64,
        chains: impl Iterator<Item = (f64, f64)>,
        contact_force: &mut [f64],
        head_displacement: &mut [f64],
    ) {
        if self.force_driven() {
            contact_force[self.driven] = prescribed_force;
            head_displacement[self.driven] = f64::NAN;
        }
        for (&j, (force, head)) in self.chained.iter().zip(chains) {
            contact_force[j] = force;
            head_displacement[j] = head;
        }
    }
}
