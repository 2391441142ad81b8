//! Masts, steady arms and droppers travelling through the moving-frame domain at -v.
//!
//! A support at line position x sits at `zeta = x - v t`. The supports inside the domain are
//! enumerated every step from the periodic pattern of one span; each one's coupling is evaluated
//! through the shape functions at its current position and scaled by a smooth fade factor near the
//! domain ends, so that supports enter and leave without a jump in stiffness. Dropper states
//! (slack or taut) follow the dropper, kept in a ring indexed by the dropper's global number.
//!
//! Point masses (dropper clamps, steady arms) travel too. A mass m fixed to the wire at a material
//! point feels the material acceleration `D^2 w/Dt^2 = w_tt - 2 v w_t' + v^2 w''` (the static sag is
//! fixed in the material, so only the dynamic part accelerates), which adds at its position
//! ```text
//! M += m g g^T      C += -2 v m g g'^T      K += v^2 m g g''^T
//! ```
//! with g, g', g'' the displacement, slope and curvature vectors there (a moving-mass term). A
//! damper c from a material point to the ground resists `Dw/Dt = w_t - v w'`:
//! ```text
//! C += c g g^T      K += -v c g g'^T
//! ```

use super::far_field::{End, FarField};
use super::stitch::MovingStitch;
use crate::dropper::Dropper;
use crate::mesh::{Mesh, SparseVector, Wire};
use crate::state::DropperRing;
use crate::supports::{PatternEntry, SupportKind};

pub use super::coupling::{fade, ActiveDropper, MassCoupling, MaterialTerms, SpringCoupling, SupportTerm};

/// The support pattern of a span (fixed) and the supports now in the domain (rewritten by every
/// [`Travelling::update`]); the droppers' states live in the simulation's state
/// ([`DropperRing`]).
#[derive(Clone, Debug)]
pub struct Travelling {
    /// The supports of one span (periodic) or of the whole line, ordered by position.
    pub pattern: Vec<PatternEntry>,
    /// The span length a periodic pattern repeats with (m); `None`: the pattern is the line.
    pub period: Option<f64>,
    /// Train speed v (m/s).
    pub speed: f64,
    pub fade_length: f64,
    /// Length at each domain end without supports (m): the outer part of each sponge is bare,
    /// damped wire, and the supports fade in after it.
    pub bare_length: f64,
    pub droppers_per_span: usize,
    /// Static dropper data per dropper of a span (of the line): F_lin, T_s (N), slack.
    pub linear_force: Vec<f64>,
    pub static_force: Vec<f64>,
    pub static_slack: Vec<bool>,
    /// Dropper stiffness kd per dropper of a span (N/m), and its compression stiffness over kd
    /// (None: linear droppers).
    pub dropper_stiffness: Vec<f64>,
    pub compression_ratio: Vec<Option<f64>>,
    /// The domain's constrained DOFs (the clamped ends), removed from every support ([`Travelling::update`]).
    constrained: Vec<usize>,
    /// Hard spots on the contact wire (line position (m), mass (kg)), sorted: not periodic.
    pub hard_spots: Vec<(f64, f64)>,
    /// Their change of the static linear force of the droppers near them (number, N), sorted.
    pub dropper_force_change: Vec<(i64, f64)>,
    /// Supports in the domain now (capacity fixed at build).
    pub springs: Vec<SpringCoupling>,
    pub droppers: Vec<ActiveDropper>,
    pub masses: Vec<MassCoupling>,
    /// Slots of the dropper ring: more than the droppers the domain can hold plus a span's.
    ring_slots: usize,
    /// The line's stitch wire, if it has one (periodic lines).
    pub stitch: Option<MovingStitch>,
    /// Stitch-wire slots taken by a new stitch wire in the last update (their DOFs to clear).
    pub entered: Vec<usize>,
    /// The layout of the stitch wire in each slot ([`MovingStitch::layout_of`]).
    pub slot_layout: Vec<usize>,
    /// The condensed line beyond each end, evaluated at the shift of the last update (far-field
    /// ends only).
    pub far_field: Option<FarField>,
}

impl Travelling {
    #[allow(clippy::too_many_arguments)] // the pattern, its static data and the domain: built once
    pub fn new(
        pattern: Vec<PatternEntry>,
        period: Option<f64>,
        speed: f64,
        fade_length: f64,
        domain_length: f64,
        linear_force: Vec<f64>,
        static_force: Vec<f64>,
        static_slack: Vec<bool>,
        dropper_stiffness: Vec<f64>,
        compression_ratio: Vec<Option<f64>>,
        constrained: Vec<usize>,
        hard_spots: Vec<(f64, f64)>,
        dropper_force_change: Vec<(i64, f64)>,
    ) -> Self {
        let droppers_per_span = linear_force.len();
        let is_mass = |k: &SupportKind| matches!(k, SupportKind::Mass { .. } | SupportKind::Damper { .. });
        let is_spring = |k: &SupportKind| matches!(k, SupportKind::Mast { .. } | SupportKind::SteadyArm { .. });
        let is_dropper = |k: &SupportKind| matches!(k, SupportKind::Dropper { .. });
        let (max_masses, max_springs, max_droppers, ring) = match period {
            Some(span_length) => {
                let spans_in_domain = (domain_length / span_length).ceil() as usize + 2;
                let count = |f: &dyn Fn(&SupportKind) -> bool| pattern.iter().filter(|p| f(&p.kind)).count();
                let max_droppers = spans_in_domain * droppers_per_span;
                (
                    spans_in_domain * count(&is_mass),
                    spans_in_domain * count(&is_spring),
                    max_droppers,
                    max_droppers + droppers_per_span + 1,
                )
            }
            None => {
                // The most of each kind within any stretch of the domain's length.
                let within = |f: &dyn Fn(&SupportKind) -> bool| {
                    let at: Vec<(f64, f64)> = pattern.iter().filter(|p| f(&p.kind)).map(|p| (p.offset, 0.0)).collect();
                    super::hard_spots::HardSpots::most_within(&at, domain_length)
                };
                let max_droppers = within(&is_dropper);
                (within(&is_mass), within(&is_spring), max_droppers, 2 * max_droppers + 1)
            }
        };
        let spots_in_domain = super::hard_spots::HardSpots::most_within(&hard_spots, domain_length);
        Travelling {
            pattern,
            period,
            speed,
            fade_length,
            bare_length: 0.0,
            droppers_per_span,
            linear_force,
            static_force,
            static_slack,
            dropper_stiffness,
            compression_ratio,
            constrained,
            springs: Vec::with_capacity(max_springs),
            masses: Vec::with_capacity(max_masses + spots_in_domain),
            hard_spots,
            dropper_force_change,
            droppers: Vec::with_capacity(max_droppers),
            ring_slots: ring,
            stitch: None,
            entered: Vec::new(),
            slot_layout: Vec::new(),
            far_field: None,
        }
    }

    /// The dropper ring these supports need, every slot empty.
    pub fn empty_ring(&self) -> DropperRing {
        DropperRing::new(self.ring_slots, self.stitch.as_ref().map_or(0, |s| s.slots))
    }

    /// Adds the line's stitch wire (its ties in the pattern: `MovingStitch::adapt_pattern`).
    pub fn with_stitch(mut self, stitch: Option<MovingStitch>) -> Self {
        if let Some(st) = &stitch {
            // Each tie is one more spring in the domain, two a span.
            self.springs.reserve_exact(self.springs.capacity() + 2 * st.slots);
            self.entered = Vec::with_capacity(st.slots);
            self.slot_layout = vec![0; st.slots];
        }
        self.stitch = stitch;
        self
    }

    /// Takes stitch wire `id`'s slot for it if another held it (recorded in `entered`).
    fn claim(&mut self, ring: &mut DropperRing, id: i64) -> Option<&MovingStitch> {
        let slot = self.stitch.as_ref()?.slot(id);
        if ring.stitch[slot] != id {
            ring.stitch[slot] = id;
            self.entered.push(slot);
        }
        self.stitch.as_ref()
    }

    /// Removes the constrained DOFs (the clamped domain ends) from every support's vectors
    /// ([`super::coupling::exclude_constrained`]).
    fn exclude(&mut self) {
        super::coupling::exclude_constrained(
            &self.constrained,
            &mut self.springs,
            &mut self.masses,
            &mut self.droppers,
        );
    }

    /// Every support's term `s u v^T` of the effective matrix `cm M + cc C + ck K`, in position
    /// order (the three lists, each enumerated in order, merged by first node): a mast or steady
    /// arm `(ck k) g g^T`, a mass `g (cm m g + cc c g' + ck k g'')^T` (its [`MassCoupling::
    /// inertia_terms`]), a dropper `(ck k) e e^T` whatever its state (the caller skips or zeroes
    /// slack ones by `dropper`, the index among [`Travelling::droppers`]); with far-field ends,
    /// their rows `(ck) e_i S_i^T` first (trailing end) and last (leading end).
    pub fn for_each_term(&self, (cm, cc, ck): (f64, f64, f64), mut visit: impl FnMut(SupportTerm)) {
        let (springs, masses, droppers) = (&self.springs, &self.masses, &self.droppers);
        let first = |g: Option<&SparseVector>| g.map_or(usize::MAX, |g| g.node_range().0);
        let spring_node = |a: usize| first(springs.get(a).map(|s| &s.g));
        let mass_node = |b: usize| first(masses.get(b).map(|m| &m.g));
        let dropper_node = |c: usize| first(droppers.get(c).map(|d| &d.law.elongation));
        let (mut a, mut b, mut c) = (0, 0, 0);
        let (mut na, mut nb, mut nc) = (spring_node(0), mass_node(0), dropper_node(0));
        // The far-field ends' rows sit on the first and the last node: first and last in order.
        let end_term =
            |u: &SparseVector, v: &SparseVector| SupportTerm { u: *u, v: *v, coefficient: ck, dropper: None };
        let end_rows = |end| self.far_field.iter().flat_map(move |f| f.rows(end).iter());
        for (u, v) in end_rows(End::Trailing) {
            visit(end_term(u, v));
        }
        while a < springs.len() || b < masses.len() || c < droppers.len() {
            let term = if na <= nb && na <= nc {
                let s = &springs[a];
                a += 1;
                na = spring_node(a);
                SupportTerm { u: s.g, v: s.g, coefficient: ck * s.stiffness, dropper: None }
            } else if nb <= nc {
                let pm = &masses[b];
                b += 1;
                nb = mass_node(b);
                let t = pm.terms(self.speed);
                // g, g' and g'' share the element's DOFs (mesh.rs).
                let mut v = pm.g;
                for k in 0..v.len {
                    v.coef[k] = (cm * t.mass + cc * t.damping) * pm.g.coef[k]
                        + (cc * t.damping_slope + ck * t.stiffness_slope) * pm.slope.coef[k]
                        + ck * t.stiffness_curvature * pm.curvature.coef[k];
                }
                SupportTerm { u: pm.g, v, coefficient: 1.0, dropper: None }
            } else {
                let d = &droppers[c];
                c += 1;
                nc = dropper_node(c);
                SupportTerm {
                    u: d.law.elongation,
                    v: d.law.elongation,
                    coefficient: ck * d.law.stiffness,
                    dropper: Some(c - 1),
                }
            };
            visit(term);
        }
        for (u, v) in end_rows(End::Leading) {
            visit(end_term(u, v));
        }
    }

    /// Most droppers that can be in the domain at once.
    pub fn dropper_capacity(&self) -> usize {
        self.droppers.capacity()
    }

    /// Enumerates the supports inside the domain at time t, without the constrained DOFs.
    /// Droppers entering take a slot of `ring` with their static state. Allocates nothing.
    pub fn update(&mut self, mesh: &Mesh, t: f64, ring: &mut DropperRing) {
        self.springs.clear();
        self.droppers.clear();
        self.masses.clear();
        self.entered.clear();
        let (start, end) = (mesh.start(), mesh.end());
        let shift = self.speed * t;
        match self.period {
            Some(l) => {
                // Spans whose supports can be inside: x = j L + offset, zeta = x - v t in (start, end).
                let j_first = ((start + shift) / l).floor() as i64 - 1;
                let j_last = ((end + shift) / l).ceil() as i64;
                for j in j_first..=j_last {
                    for e in 0..self.pattern.len() {
                        let entry = self.pattern[e];
                        self.place(
                            mesh,
                            ring,
                            entry,
                            j as f64 * l + entry.offset,
                            shift,
                            j * self.droppers_per_span as i64,
                        );
                    }
                }
            }
            None => {
                let first = self.pattern.partition_point(|p| p.offset - shift <= start);
                for e in first..self.pattern.len() {
                    let entry = self.pattern[e];
                    if entry.offset - shift >= end {
                        break;
                    }
                    self.place(mesh, ring, entry, entry.offset, shift, 0);
                }
            }
        }
        self.add_hard_spots(mesh, shift);
        self.exclude();
        if let Some(f) = &mut self.far_field {
            f.update(shift);
        }
        if let Some(st) = &self.stitch {
            for (layout, &id) in self.slot_layout.iter_mut().zip(&ring.stitch) {
                *layout = st.layout_of(id);
            }
        }
    }

    /// Adds the support `entry` at line position x if it is inside the domain; a dropper `index`
    /// is dropper `first_id + index` along the line.
    fn place(&mut self, mesh: &Mesh, ring: &mut DropperRing, entry: PatternEntry, x: f64, shift: f64, first_id: i64) {
        let zeta = x - shift;
        let f = fade(zeta, mesh.start() + self.bare_length, mesh.end() - self.bare_length, self.fade_length);
        if f <= 0.0 {
            return;
        }
        let loc = mesh.locate(zeta);
        match entry.kind {
            SupportKind::Mast { stiffness } => self
                .springs
                .push(SpringCoupling { g: mesh.displacement_at(loc, Wire::Carrier), stiffness: f * stiffness }),
            SupportKind::SteadyArm { stiffness } => self
                .springs
                .push(SpringCoupling { g: mesh.displacement_at(loc, Wire::Contact), stiffness: f * stiffness }),
            SupportKind::Mass { mass, wire } => self.masses.push(MassCoupling {
                g: mesh.displacement_at(loc, wire),
                slope: mesh.slope_at(loc, wire),
                curvature: mesh.curvature_at(loc, wire),
                mass: f * mass,
                damping: 0.0,
            }),
            SupportKind::Damper { damping, wire } => self.masses.push(MassCoupling {
                g: mesh.displacement_at(loc, wire),
                slope: mesh.slope_at(loc, wire),
                curvature: mesh.curvature_at(loc, wire),
                mass: 0.0,
                damping: f * damping,
            }),
            // Static only: in the line's statics, not the dynamics about them.
            SupportKind::Weight { .. } => {}
            SupportKind::StitchTie { tie } => {
                let span = first_id / self.droppers_per_span.max(1) as i64;
                let st = self.stitch.as_ref().expect("ties come with the stitch wire");
                let (_, rel, node, t) = st.ties[tie];
                let id = st.stitch_id(span, rel);
                // Its elongation z - w_m(zeta).
                let g = self.claim(ring, id).expect("a stitch wire").node_less_wire(mesh, loc, Wire::Carrier, id, node);
                self.springs.push(SpringCoupling { g, stiffness: f * t });
            }
            SupportKind::Dropper { index } => {
                let id = first_id + index as i64;
                let slot = id.rem_euclid(ring.id.len() as i64) as usize;
                if ring.id[slot] != id {
                    ring.id[slot] = id;
                    ring.slack[slot] = self.static_slack[index];
                    ring.last_switch[slot] = 0;
                }
                // A hard spot's weight adds to the tension of the droppers near it (taut: its
                // static tension is its linear force).
                let change = super::hard_spots::HardSpots::dropper_force_change(&self.dropper_force_change, id);
                let span = first_id / self.droppers_per_span.max(1) as i64;
                let hang = self
                    .stitch
                    .as_ref()
                    .and_then(|st| st.hang[index].map(|(rel, node)| (st.stitch_id(span, rel), node)));
                let elongation = match hang {
                    None => mesh.relative_displacement_at(loc),
                    // Hanging from a stitch wire: its node above, the contact wire below.
                    Some((id, node)) => {
                        self.claim(ring, id).expect("a stitch wire").node_less_wire(mesh, loc, Wire::Contact, id, node)
                    }
                };
                let law = Dropper {
                    elongation,
                    stiffness: f * self.dropper_stiffness[index],
                    linear_static_force: f * (self.linear_force[index] + change),
                    static_force: f * (self.static_force[index] + if self.static_slack[index] { 0.0 } else { change }),
                    compression_ratio: self.compression_ratio[index],
                };
                self.droppers.push(ActiveDropper { law, id, slot, position: x });
            }
        }
    }

    /// The hard spots now in the domain, each inserted among the masses in position order (the
    /// capacity holds the most the domain can see at once: no allocation).
    fn add_hard_spots(&mut self, mesh: &Mesh, shift: f64) {
        let (start, end) = (mesh.start(), mesh.end());
        let first = self.hard_spots.partition_point(|s| s.0 - shift <= start);
        for k in first..self.hard_spots.len() {
            let (x, mass) = self.hard_spots[k];
            let zeta = x - shift;
            if zeta >= end {
                break;
            }
            let f = fade(zeta, start + self.bare_length, end - self.bare_length, self.fade_length);
            let loc = mesh.locate(zeta);
            let coupling = MassCoupling {
                g: mesh.displacement_at(loc, Wire::Contact),
                slope: mesh.slope_at(loc, Wire::Contact),
                curvature: mesh.curvature_at(loc, Wire::Contact),
                mass: f * mass,
                damping: 0.0,
            };
            let node = coupling.g.node_range().0;
            let at = self.masses.partition_point(|m| m.g.node_range().0 <= node);
            self.masses.insert(at, coupling);
        }
    }
}
