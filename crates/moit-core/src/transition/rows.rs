//! A journey's rows: one layout for walking and standing, so a run that switches
//! primitives is one CSV (`moit run --transition`).
//!
//! ```text
//!   t, primitive (walk|stand), mode, support (walk: ss; stand: ds|ss), action
//!   (none|speed|energy), hip_x, hip_y, hip_vx (world), q1, q1_dot (the support leg's
//!   angle from the vertical and its rate; standing: the front leg's,
//!   q1 = atan2(x_front − x_hip, h), as figs. 7.11 and 7.13 plot it), kinetic_energy (J),
//!   event (`guard-` just before a jump, `guard+` just after, `stop`/`go` at a switch)
//! ```

use std::io::Write;

use crate::hybrid::Mode;
use crate::models::Model;
use crate::models::stance::draw::Placement;
use crate::sim::{Event, StepView};

use super::Primitive;

/// One row of a journey.
#[derive(Debug, Clone, PartialEq)]
pub struct JourneyRow {
    /// Time (s).
    pub t: f64,
    /// The primitive running.
    pub primitive: Primitive,
    /// The model's mode name.
    pub mode: String,
    /// The support phase: `ss` while walking (one foot), `ds` or `ss` standing.
    pub support: &'static str,
    /// The action: `none`, `speed` or `energy`.
    pub action: &'static str,
    /// The hip's position (m).
    pub hip: (f64, f64),
    /// The hip's horizontal speed (m/s).
    pub hip_vx: f64,
    /// The support leg's angle from the vertical (rad) and its rate (rad/s).
    pub q1: (f64, f64),
    /// Kinetic energy (J).
    pub kinetic_energy: f64,
    /// The event this row marks (empty for a plain sample).
    pub event: String,
}

/// What a row needs to know besides the state.
pub(super) struct Context<'a> {
    pub model: &'a dyn Model,
    pub primitive: Primitive,
    pub placement: &'a Placement,
    /// The stance's action without a schedule.
    pub action: &'static str,
}

/// A state seen during a step, turned into a row after it.
pub(super) struct Raw {
    pub t: f64,
    pub mode: Mode,
    pub x: Vec<f64>,
    pub event: String,
}

/// Keeps a journey's rows.
pub(super) struct Recorder {
    pub every: Option<f64>,
    next: f64,
    pub raw: Vec<Raw>,
    pub rows: Vec<JourneyRow>,
}

impl Recorder {
    pub fn new(every: Option<f64>) -> Self {
        Self {
            every: every.filter(|e| e.is_finite() && *e > 0.0),
            next: f64::NAN,
            raw: Vec::new(),
            rows: Vec::new(),
        }
    }

    pub fn on_step(&mut self, step: &StepView<'_>, x: &[f64]) {
        let Some(dt) = self.every else {
            self.raw.push(Raw {
                t: step.t1(),
                mode: step.mode(),
                x: x.to_vec(),
                event: String::new(),
            });
            return;
        };
        if self.next.is_nan() {
            self.next = (step.t0() / dt).ceil() * dt;
        }
        while self.next <= step.t1() {
            let mut y = vec![0.0; x.len()];
            step.state_at(self.next, &mut y);
            self.raw.push(Raw {
                t: self.next,
                mode: step.mode(),
                x: y,
                event: String::new(),
            });
            self.next += dt;
        }
    }

    pub fn on_event(&mut self, e: &Event<'_>) {
        self.raw.push(Raw {
            t: e.t,
            mode: e.mode_before,
            x: e.x_before.to_vec(),
            event: format!("{}-", e.guard_name),
        });
        if let Some(m) = e.mode_after {
            self.raw.push(Raw {
                t: e.t,
                mode: m,
                x: e.x_after.to_vec(),
                event: format!("{}+", e.guard_name),
            });
        }
    }
}

/// The row of `(t, mode, x)`.
pub(super) fn row_of(c: &Context<'_>, t: f64, mode: Mode, x: &[f64], event: &str) -> JourneyRow {
    let name = c.model.mode_name(mode).into_owned();
    if let (Primitive::Stand, Some(stance)) = (c.primitive, c.model.as_stance()) {
        let speed = if c.action == "speed" { 0.0 } else { 1.0 };
        let (support, action) = crate::models::stance::support_and_action(&name, speed);
        let (_, front) = stance.feet(c.placement);
        let hip = stance.hip(x, c.placement);
        let (a, h) = (front.0 - hip.0, hip.1 - front.1);
        return JourneyRow {
            t,
            primitive: c.primitive,
            mode: name,
            support,
            action,
            hip,
            hip_vx: x[1],
            q1: (a.atan2(h), -h * x[1] / (a * a + h * h)),
            kinetic_energy: 0.5 * stance.m * x[1] * x[1],
            event: event.to_string(),
        };
    }
    let (hip, hip_vx, ke) = match c.model.biped() {
        Some(b) => {
            let s = b.support(mode, x);
            (s.hip, s.hip_velocity.0, s.kinetic_energy)
        }
        None => ((f64::NAN, f64::NAN), f64::NAN, f64::NAN),
    };
    let dof = c.model.dof().unwrap_or(0);
    JourneyRow {
        t,
        primitive: c.primitive,
        mode: name,
        support: "ss",
        action: c.action,
        hip,
        hip_vx,
        q1: (x[0], if dof > 0 { x[dof] } else { f64::NAN }),
        kinetic_energy: ke,
        event: event.to_string(),
    }
}

/// The CSV header of [`write_rows_csv`].
pub const HEADER: &str =
    "t,primitive,mode,support,action,hip_x,hip_y,hip_vx,q1,q1_dot,kinetic_energy,event";

/// Write rows as CSV (the header names the columns; numbers in full precision).
pub fn write_rows_csv<W: Write>(mut w: W, rows: &[JourneyRow]) -> std::io::Result<()> {
    writeln!(w, "{HEADER}")?;
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            r.t,
            r.primitive.name(),
            r.mode,
            r.support,
            r.action,
            r.hip.0,
            r.hip.1,
            r.hip_vx,
            r.q1.0,
            r.q1.1,
            r.kinetic_energy,
            r.event
        )?;
    }
    w.flush()
}
