//! What to draw and in which colours.
//!
//! Colours are straight (not premultiplied) RGBA in sRGB space, 0–1; the renderer blends in sRGB
//! space like egui does, and the offscreen PNG holds these values unchanged where a colour is opaque.

use crate::contact::ContactKind;

/// An RGBA colour, sRGB, straight alpha.
pub type Rgba = [f32; 4];

/// Builds an opaque colour from 8-bit sRGB components.
pub const fn rgb8(r: u8, g: u8, b: u8) -> Rgba {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// Builds a colour from 8-bit sRGB components and an alpha in 0–1.
pub const fn rgba8(r: u8, g: u8, b: u8, a: f32) -> Rgba {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, a]
}

/// The renderer's colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Palette {
    pub background: Rgba,
    pub pinion_fill: Rgba,
    pub gear_fill: Rgba,
    pub outline: Rgba,
    pub ghost: Rgba,
    pub base_circle: Rgba,
    pub pitch_circle: Rgba,
    pub tip_circle: Rgba,
    pub line_of_action: Rgba,
    pub path_of_contact: Rgba,
    pub involute_contact: Rgba,
    pub pinion_tip_contact: Rgba,
    pub gear_tip_contact: Rgba,
    /// Any back-flank contact (the backlash closed: rattle).
    pub back_flank_contact: Rgba,
    pub force_arrow: Rgba,
    pub overlap_bar: Rgba,
    pub centre_mark: Rgba,
}

impl Default for Palette {
    fn default() -> Self {
        Self {
            background: rgb8(24, 27, 33),
            pinion_fill: rgb8(74, 118, 168),
            gear_fill: rgb8(176, 124, 64),
            outline: rgb8(12, 14, 18),
            ghost: rgba8(220, 220, 230, 0.35),
            base_circle: rgba8(120, 200, 255, 0.55),
            pitch_circle: rgba8(255, 255, 255, 0.45),
            tip_circle: rgba8(255, 170, 120, 0.55),
            line_of_action: rgb8(236, 222, 92),
            path_of_contact: rgb8(255, 248, 200),
            involute_contact: rgb8(60, 220, 110),
            pinion_tip_contact: rgb8(236, 52, 84),
            gear_tip_contact: rgb8(190, 80, 240),
            back_flank_contact: rgb8(255, 140, 0),
            force_arrow: rgb8(250, 250, 250),
            overlap_bar: rgb8(0, 230, 230),
            centre_mark: rgb8(230, 230, 230),
        }
    }
}

impl Palette {
    /// The marker colour of a contact type.
    pub fn contact(&self, kind: ContactKind) -> Rgba {
        match kind {
            ContactKind::InvoluteInvolute => self.involute_contact,
            ContactKind::PinionTipOnGearFlank => self.pinion_tip_contact,
            ContactKind::GearTipOnPinionFlank => self.gear_tip_contact,
        }
    }

    /// The marker colour of a contact frame: its type's, or the back-flank colour.
    pub fn contact_frame(&self, c: &crate::scene::ContactFrame) -> Rgba {
        if c.back_flank {
            self.back_flank_contact
        } else {
            self.contact(c.kind)
        }
    }
}

/// Smallest and largest bearing-deflection exaggeration offered.
pub const EXAGGERATION_LIMITS: (f64, f64) = (
    crate::config::limits::DEFLECTION_EXAGGERATION.min,
    crate::config::limits::DEFLECTION_EXAGGERATION.max,
);

/// What the scene shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Bearing deflections are drawn this many times their true size (1–2000).
    pub exaggeration: f64,
    /// Draw the undeflected position of each gear as a ghost outline.
    pub show_ghost: bool,
    /// Base, pitch and tip circles.
    pub show_circles: bool,
    /// The theoretical straight line of action and the path of contact on it.
    pub show_line_of_action: bool,
    /// The traced path of contact (points collected over the mesh cycle).
    pub show_trace: bool,
    /// The trace is drawn with its distance from the line of action multiplied by this (≥ 1), so
    /// that the departure at entry and exit shows at any zoom.
    pub trace_magnification: f64,
    /// Force arrows along the contact normal.
    pub show_force_arrows: bool,
    /// The overlap δ drawn as a bar along the normal, magnified this many times (0: hidden).
    pub overlap_magnification: f64,
    /// Force [N] that gets a marker of the reference size and an arrow of `arrow_length_px`.
    pub reference_force: f64,
    /// Arrow length at the reference force [px].
    pub arrow_length_px: f64,
    /// Outline stroke width [px].
    pub outline_width_px: f64,
    /// Longest outline segment on screen before the outline is refined [px].
    pub max_segment_px: f64,
    pub palette: Palette,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            exaggeration: 1.0,
            show_ghost: true,
            show_circles: true,
            show_line_of_action: true,
            show_trace: true,
            trace_magnification: 1.0,
            show_force_arrows: true,
            overlap_magnification: 0.0,
            // About the static tooth force of the paper set, M / g_g = 1000 N m / 47 mm.
            reference_force: 21_000.0,
            arrow_length_px: 70.0,
            outline_width_px: 1.3,
            max_segment_px: 2.0,
            palette: Palette::default(),
        }
    }
}

impl RenderOptions {
    /// Marker radius [px] of a contact carrying `force` [N]: the area grows with the force, from
    /// 5 px (no load) to 14 px at 2.5 × the reference force.
    pub fn marker_radius_px(&self, force: f64) -> f64 {
        let f = (force / self.reference_force.max(1e-9)).clamp(0.0, 2.5);
        5.0 + 5.7 * f.sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ContactFrame;

    #[test]
    fn back_flank_contacts_get_their_own_colour_distinct_from_every_contact_type() {
        let pal = Palette::default();
        let kinds = [
            ContactKind::InvoluteInvolute,
            ContactKind::PinionTipOnGearFlank,
            ContactKind::GearTipOnPinionFlank,
        ];
        for kind in kinds {
            let mut c = ContactFrame {
                pinion_tooth: 0,
                gear_tooth: 0,
                kind,
                point: [0.0; 2],
                normal: [0.0, 1.0],
                force: 1.0,
                overlap: 0.0,
                distance_from_line_of_action: 0.0,
                back_flank: false,
            };
            assert_eq!(pal.contact_frame(&c), pal.contact(kind));
            c.back_flank = true;
            assert_eq!(pal.contact_frame(&c), pal.back_flank_contact);
            for other in kinds {
                assert_ne!(pal.back_flank_contact, pal.contact(other));
            }
        }
    }
}
