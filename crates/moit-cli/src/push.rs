//! `--push T:DV`: its parsing and the velocity change it makes, for `moit run` with or
//! without transitions.

use anyhow::bail;
use moit_core::models::Model;
use moit_core::sim::Simulation;

/// One `--push`: its time and velocity change (one entry: a push forward of that size).
#[derive(Debug, Clone, PartialEq)]
pub struct PushAt {
    /// Time (s).
    pub t: f64,
    /// The size forward, or the velocity change per coordinate.
    pub dv: Vec<f64>,
}

/// Parse `--push T:DV[,DV...]`; the error names the flag and says the format.
pub fn parse_push(text: &str) -> anyhow::Result<PushAt> {
    let format = "expected T:SIZE or T:DV1,DV2,... (seconds : rad/s or m/s)";
    let Some((t, dv)) = text.split_once(':') else {
        bail!("--push {text}: {format}");
    };
    let t: f64 = t
        .trim()
        .parse()
        .map_err(|_| anyhow::anyhow!("--push {text}: time '{t}' is not a number; {format}"))?;
    if !(t.is_finite() && t >= 0.0) {
        bail!("--push {text}: the time must be a finite number of seconds >= 0");
    }
    let dv = dv
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    anyhow::anyhow!("--push {text}: '{v}' is not a finite number; {format}")
                })
        })
        .collect::<anyhow::Result<Vec<f64>>>()?;
    Ok(PushAt { t, dv })
}

/// The velocity change of `push` at the simulation's current state: one entry on a model
/// with several coordinates is a push forward of that size.
pub fn velocity_change(sim: &Simulation<Box<dyn Model>>, push: &PushAt) -> Vec<f64> {
    if push.dv.len() == 1 && sim.system().dof().is_some_and(|d| d > 1) {
        let forward = sim
            .system()
            .forward_push(sim.mode(), sim.state(), sim.input())
            .unwrap_or_default();
        forward.iter().map(|f| f * push.dv[0]).collect()
    } else {
        push.dv.clone()
    }
}
