//! The frame's checks: which tables each frame reads, and the moving frame's domain (interior,
//! absorbing layers and their parts, fade, the speed below the lowest wave speed).

use super::{within, Check};
use crate::scenario::{Frame, Scenario};
use crate::ScenarioError;

pub(super) fn frame(s: &Scenario) -> Check {
    let c = &s.catenary;
    match s.frame {
        Frame::Resting if c.line.is_some() || c.tension_sections.is_some() => {
            if s.moving_frame.is_some() {
                return Err(ScenarioError::inconsistent("moving_frame", "only read with frame = \"moving\""));
            }
            Ok(())
        }
        Frame::Resting => {
            let spans = c.spans.ok_or_else(|| {
                ScenarioError::inconsistent(
                    "catenary.spans",
                    "required with frame = \"resting\" (the number of spans of the section), or a [catenary.line]",
                )
            })?;
            if spans == 0 || spans > 10_000 {
                return Err(ScenarioError::out_of_range("catenary.spans", spans, "1 ..= 10000"));
            }
            if s.moving_frame.is_some() {
                return Err(ScenarioError::inconsistent("moving_frame", "only read with frame = \"moving\""));
            }
            Ok(())
        }
        Frame::Moving => {
            if c.spans.is_some() {
                return Err(ScenarioError::inconsistent(
                    "catenary.spans",
                    "not used with frame = \"moving\": the moving frame simulates an endless periodic catenary, or a \
                     [catenary.line]",
                ));
            }
            let m = s.moving_frame.as_ref().ok_or_else(|| {
                ScenarioError::inconsistent(
                    "moving_frame",
                    "table required with frame = \"moving\" (at least interior_length)",
                )
            })?;
            within(
                "moving_frame.interior_length",
                m.interior_length,
                2.0 * s.mesh.target_element_length.max(0.0),
                100.0 * c.span_length,
                "m",
            )?;
            within("moving_frame.sponge_length", m.sponge_length, 0.0, 100.0 * c.span_length, "m")?;
            within("moving_frame.trailing_sponge_damping", m.trailing_sponge_damping, 0.0, 1.0e5, "kg/(s m)")?;
            within("moving_frame.trailing_sponge_exponent", m.trailing_sponge_exponent, 0.0, 10.0, "")?;
            within("moving_frame.leading_sponge_damping", m.leading_sponge_damping, 0.0, 1.0e5, "kg/(s m)")?;
            within("moving_frame.leading_sponge_exponent", m.leading_sponge_exponent, 0.0, 10.0, "")?;
            sponge_layers(s, m)?;
            within(
                "moving_frame.fade_length",
                m.fade_length,
                0.0,
                m.sponge_length + 0.5 * m.interior_length,
                "m (up to the sponge length plus half the interior)",
            )?;
            let wave = c.lowest_wave_speed();
            if s.load.speed.is_nan() || s.load.speed >= wave {
                return Err(ScenarioError::out_of_range("load.speed", s.load.speed, format!("< {wave:.2} m/s, the lowest wave speed sqrt(T / rhoA) of the wires: the moving-frame model needs T > rhoA v^2")));
            }
            Ok(())
        }
    }
}

/// `moving_frame.sponge_element_length`: between the interior's and the layer's length, and
/// not with far-field ends; `moving_frame.bare_length`: within the layer, and not with far-field
/// ends (their exterior carries supports up to the end).
fn sponge_layers(s: &Scenario, m: &crate::scenario::MovingFrameSpec) -> Check {
    // No layer at all: its parts are what is left over, not what is wrong.
    if m.sponge_length == 0.0 && (m.bare_length > 0.0 || m.sponge_element_length.is_some()) {
        return Err(ScenarioError::inconsistent(
            "moving_frame.sponge_length",
            format!(
                "= 0 m leaves no absorbing layer, but moving_frame.bare_length = {} m and moving_frame.sponge_element_length \
                 = {} describe one: give the layer a length (>= bare_length), or remove those keys as well",
                m.bare_length,
                m.sponge_element_length.map_or("(none)".to_string(), |h| format!("{h} m"))
            ),
        ));
    }
    within(
        "moving_frame.bare_length",
        m.bare_length,
        0.0,
        m.sponge_length.max(0.0),
        "m (up to moving_frame.sponge_length)",
    )?;
    if m.end_condition == crate::scenario::EndCondition::FarField && m.bare_length > 0.0 {
        return Err(ScenarioError::inconsistent(
            "moving_frame.bare_length",
            "far-field ends condense a line with its supports up to the end: leave the ends' supports in (bare_length = 0)",
        ));
    }
    if let Some(h) = m.sponge_element_length {
        let fine = s.mesh.target_element_length.max(0.0);
        within(
            "moving_frame.sponge_element_length",
            h,
            fine,
            m.sponge_length.max(fine),
            "m (from mesh.target_element_length to moving_frame.sponge_length)",
        )?;
        // Measured: a far-field end on coarse elements makes the end node oscillate at
        // the step's Nyquist rate until the run diverges (docs/moving-frame.md).
        if m.end_condition == crate::scenario::EndCondition::FarField && h > fine {
            return Err(ScenarioError::inconsistent(
                "moving_frame.sponge_element_length",
                "far-field ends need the sponges at the interior's element length (on coarser end elements \
                 the end node oscillates until the run diverges); leave it out, or use clamped ends with \
                 coarse layers",
            ));
        }
    }
    Ok(())
}
