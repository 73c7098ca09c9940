//! The colours the panels share.

use eframe::egui::Color32;

/// The window's background: eframe clears to it (see [`super::panel_frame`]).
pub(crate) const BACKGROUND: Color32 = Color32::from_rgb(22, 24, 30);
pub(super) const ERROR_COLOR: Color32 = Color32::from_rgb(255, 110, 100);
pub(crate) const TRAJECTORY_RGB: [u8; 3] = [110, 180, 255];
pub(super) const CYCLE_COLOR: Color32 = Color32::from_rgb(245, 245, 245);
/// The predicted cycle `g · C_ref`, beside the measured one.
pub(super) const PREDICTED_COLOR: Color32 = Color32::from_rgb(190, 255, 90);
pub(super) const NOW_COLOR: Color32 = Color32::from_rgb(255, 240, 120);
/// Colours of event markers, by guard in order of first appearance.
pub(super) const EVENT_COLORS: [Color32; 5] = [
    Color32::from_rgb(255, 170, 60),
    Color32::from_rgb(120, 230, 140),
    Color32::from_rgb(240, 110, 200),
    Color32::from_rgb(160, 140, 255),
    Color32::from_rgb(90, 220, 230),
];
pub(super) const PUSH_COLOR: Color32 = Color32::from_rgb(255, 90, 90);
/// Age bands of the fading trajectory (oldest faintest).
pub(super) const FADE_BANDS: usize = 8;
/// The stance's speed action (the schedule's outward quarters) and energy action (its
/// inward quarters).
pub(super) const SPEED_COLOR: Color32 = Color32::from_rgb(255, 170, 60);
pub(super) const ENERGY_COLOR: Color32 = Color32::from_rgb(120, 230, 140);
/// The support leg's journey: walking and standing.
pub(super) const WALK_COLOR: Color32 = Color32::from_rgb(110, 180, 255);
pub(super) const STAND_COLOR: Color32 = Color32::from_rgb(255, 170, 60);
/// The fish's four plotted joints, in the selector's order.
pub(super) const JOINT_COLORS: [Color32; 4] = [
    Color32::from_rgb(110, 180, 255),
    Color32::from_rgb(255, 170, 60),
    Color32::from_rgb(120, 230, 140),
    Color32::from_rgb(240, 110, 200),
];
