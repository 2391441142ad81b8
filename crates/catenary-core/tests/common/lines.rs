//! The bridge line of differing spans (tests/line.rs, tests/far_field.rs).
#![allow(dead_code)]

use catenary_core::Scenario;

pub const CARRIER: (f64, f64) = (1.07, 16000.0); // mass per length (kg/m), tension (N)
pub const CONTACT: (f64, f64) = (1.35, 22000.0);
pub const MAST_STIFFNESS: f64 = 5.0e5; // N/m
pub const ARM_STIFFNESS: f64 = 2000.0; // N/m
pub const DROPPER_STIFFNESS: f64 = 1.0e5; // N/m
pub const ENCUMBRANCE: f64 = 1.2; // m
pub const INTERIOR: f64 = 120.0;

/// Six spans of 48, 60, 54, 45, 60 and 60 m, supports 2 to 4 lowered by 0.15, 0.30 and 0.10 m
/// (a low bridge) with system heights 1.0 and 0.8 m, droppers of each span's own layout and pre-sag;
/// two-sided droppers, bending stiffness 0.01 N m^2 (a string: boundary layer sqrt(EI/T) < 1 mm).
pub fn bridge_line(frame: &str, element_length: f64) -> Scenario {
    let (moving, load) = if frame == "moving" {
        (format!("[moving_frame]\ninterior_length = {INTERIOR}\nsponge_length = 24.0\n"), 100.0)
    } else {
        (String::new(), 10.0)
    };
    let text = format!(
        r#"
name = "bridge"
frame = "{frame}"
[catenary]
span_length = 60.0
encumbrance = {ENCUMBRANCE}
carrier_wire = {{ mass_per_length = {}, bending_stiffness = 0.01, tension = {}, damping = 0.0 }}
contact_wire = {{ mass_per_length = {}, bending_stiffness = 0.01, tension = {}, damping = 0.0 }}
masts = {{ stiffness = {MAST_STIFFNESS} }}
steady_arm = {{ mass = 0.0, stiffness = {ARM_STIFFNESS} }}
[catenary.droppers]
positions = [5.0, 15.0, 25.0, 35.0, 45.0, 55.0]
stiffness = {DROPPER_STIFFNESS}
kind = "two_sided"
pre_sag = 0.04
[[catenary.line.spans]]
length = 48.0
dropper_positions = [4.0, 12.0, 20.0, 28.0, 36.0, 44.0]
[[catenary.line.spans]]
contact_wire_height = -0.15
encumbrance = 1.0
[[catenary.line.spans]]
length = 54.0
contact_wire_height = -0.30
encumbrance = 0.8
dropper_positions = [6.0, 18.0, 27.0, 36.0, 48.0]
pre_sag_at_droppers = [0.0, 0.02, 0.025, 0.02, 0.0]
[[catenary.line.spans]]
length = 45.0
contact_wire_height = -0.10
dropper_positions = [7.5, 22.5, 37.5]
pre_sag = 0.01
[[catenary.line.spans]]
[[catenary.line.spans]]
{}{moving}
"#,
        CARRIER.0,
        CARRIER.1,
        CONTACT.0,
        CONTACT.1,
        super::scenarios::prescribed_force_tables(element_length, load, 0.5)
    );
    Scenario::from_toml(&text).unwrap()
}
