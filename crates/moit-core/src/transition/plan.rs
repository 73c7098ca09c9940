//! Transition requests and their settings, as the CLI (`--transition stop@6`), scenario
//! files (`[[transition]]`) and the game API give them.
//!
//! ```text
//!   stop@T[,eps_speed=E][,schedule=fast|none][,eps_energy=E][,region=proportional|geometric]
//!         [,foot=F][,slow_to=E]
//!   go@T[,rule=scaled|support-leg][,ramp=R][,pace=P]
//! ```
//!
//! ```
//! use moit_core::transition::{Planned, Request, VelocityRule};
//!
//! let p = Planned::parse("go@16,rule=support-leg,ramp=0.02").unwrap();
//! assert_eq!((p.request, p.after), (Request::Go, 16.0));
//! assert_eq!(p.go.rule, VelocityRule::SupportLeg);
//! let err = Planned::parse("stop@6,eps_energy=2").unwrap_err().to_string();
//! assert!(err.contains("eps_energy"), "{err}");
//! ```

use crate::Error;
use crate::models::stance::Region;

/// What a transition does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Request {
    /// Walk → stance at the next heel strike.
    Stop,
    /// Stance → walk at the next mid-stance moving forward.
    Go,
}

impl Request {
    /// `stop` or `go`.
    pub fn name(self) -> &'static str {
        match self {
            Request::Stop => "stop",
            Request::Go => "go",
        }
    }
}

/// How a stop sets up the stance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopSettings {
    /// The stance's speed action; `None`: `max(1, 1.05 v/(ω0 q_s))` from the hip's speed.
    pub eps_speed: Option<f64>,
    /// Whether the fast-convergence schedule runs (else the speed action alone).
    pub fast: bool,
    /// The schedule's energy action on the inward quarters.
    pub eps_energy: f64,
    /// The support-region rule.
    pub region: Region,
    /// Foot half-length (m).
    pub foot: f64,
    /// 7.3.3's alternative: first slow the walker to this speed action for a step.
    pub slow_to: Option<f64>,
}

impl Default for StopSettings {
    fn default() -> Self {
        Self {
            eps_speed: None,
            fast: true,
            eps_energy: 0.8,
            region: Region::Proportional,
            foot: 0.05,
            slow_to: None,
        }
    }
}

/// How a go sets the walker's velocities.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VelocityRule {
    /// All velocities the cycle's times `ε_w = q̇/v*`, the walker under the speed action
    /// `ε_w` (7.3.3): exactly on the time-scaled cycle.
    Scaled,
    /// The stance leg's rate from the hip's speed, the swing leg's the cycle's (7.3.2).
    SupportLeg,
}

/// How a go starts the walker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoSettings {
    /// The velocity rule.
    pub rule: VelocityRule,
    /// Ramp the walker's speed action back to 1 by at most this much per step.
    pub ramp: Option<f64>,
    /// The hip speed to start walking at, as a fraction of the gait's post-strike hip
    /// speed `v*`: the stance winds its wobble up to it first (the scaled rule then walks
    /// under the speed action `pace`).
    pub pace: f64,
}

impl Default for GoSettings {
    fn default() -> Self {
        Self {
            rule: VelocityRule::Scaled,
            ramp: None,
            pace: 1.0,
        }
    }
}

/// A request with its time and settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// Stop or go.
    pub request: Request,
    /// It fires at the first eligible event at or after this time (s).
    pub after: f64,
    /// A stop's settings.
    pub stop: StopSettings,
    /// A go's settings.
    pub go: GoSettings,
}

fn bad(field: &str, message: impl Into<String>) -> Error {
    Error::Invalid {
        field: format!("transition.{field}"),
        message: message.into(),
    }
}

fn number(field: &str, text: &str, lo: f64, hi: f64) -> Result<f64, Error> {
    let v: f64 = text.trim().parse().map_err(|_| {
        bad(
            field,
            format!("'{text}' is not a number (allowed [{lo}, {hi}])"),
        )
    })?;
    if !(v.is_finite() && v >= lo && v <= hi) {
        return Err(Error::OutOfRange {
            field: format!("transition.{field}"),
            value: v,
            range: format!("[{lo}, {hi}]"),
        });
    }
    Ok(v)
}

impl Planned {
    /// A request with default settings.
    pub fn new(request: Request, after: f64) -> Self {
        Self {
            request,
            after,
            stop: StopSettings::default(),
            go: GoSettings::default(),
        }
    }

    /// Parse `stop@T[,key=value...]` or `go@T[,key=value...]` (module docs); errors name
    /// the key and its allowed values.
    pub fn parse(text: &str) -> Result<Self, Error> {
        let mut parts = text.split(',');
        let head = parts.next().unwrap_or_default();
        let (kind, at) = head.split_once('@').ok_or_else(|| {
            bad(
                "request",
                format!("'{text}': expected stop@T or go@T (T in seconds)"),
            )
        })?;
        let request = match kind.trim() {
            "stop" => Request::Stop,
            "go" | "walk" => Request::Go,
            other => return Err(bad("request", format!("'{other}' is not one of stop, go"))),
        };
        let after = number("at", at, 0.0, 1e9)?;
        let mut p = Self::new(request, after);
        for kv in parts {
            let (k, v) = kv
                .split_once('=')
                .ok_or_else(|| bad(kv, "expected key=value"))?;
            p.set(k.trim(), v.trim())?;
        }
        Ok(p)
    }

    /// The text [`Planned::parse`] reads back (the settings that differ from the
    /// defaults).
    pub fn to_text(&self) -> String {
        let mut t = format!("{}@{}", self.request.name(), self.after);
        match self.request {
            Request::Stop => {
                let s = &self.stop;
                let d = StopSettings::default();
                if let Some(e) = s.eps_speed {
                    t += &format!(",eps_speed={e}");
                }
                if s.fast != d.fast {
                    t += ",schedule=none";
                }
                if s.eps_energy != d.eps_energy {
                    t += &format!(",eps_energy={}", s.eps_energy);
                }
                if s.region != d.region {
                    t += ",region=geometric";
                }
                if s.foot != d.foot {
                    t += &format!(",foot={}", s.foot);
                }
                if let Some(e) = s.slow_to {
                    t += &format!(",slow_to={e}");
                }
            }
            Request::Go => {
                if self.go.rule == VelocityRule::SupportLeg {
                    t += ",rule=support-leg";
                }
                if let Some(r) = self.go.ramp {
                    t += &format!(",ramp={r}");
                }
                if self.go.pace != 1.0 {
                    t += &format!(",pace={}", self.go.pace);
                }
            }
        }
        t
    }

    /// Set one setting by key (the keys of [`Planned::parse`]).
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), Error> {
        let stop_keys = "eps_speed, schedule, eps_energy, region, foot, slow_to";
        let go_keys = "rule, ramp, pace";
        match (self.request, key) {
            (Request::Stop, "eps_speed") => {
                self.stop.eps_speed = Some(number(key, value, 1.0, 10.0)?)
            }
            (Request::Stop, "schedule") => {
                self.stop.fast = match value {
                    "fast" | "1" => true,
                    "none" | "0" => false,
                    _ => return Err(bad(key, format!("'{value}' is not one of fast, none"))),
                }
            }
            (Request::Stop, "eps_energy") => self.stop.eps_energy = number(key, value, 0.1, 1.0)?,
            (Request::Stop, "region") => {
                self.stop.region = match value {
                    "proportional" | "0" => Region::Proportional,
                    "geometric" | "1" => Region::Geometric,
                    _ => {
                        return Err(bad(
                            key,
                            format!("'{value}' is not one of proportional, geometric"),
                        ));
                    }
                }
            }
            (Request::Stop, "foot") => self.stop.foot = number(key, value, 0.0, 0.5)?,
            (Request::Stop, "slow_to") => self.stop.slow_to = Some(number(key, value, 0.2, 1.0)?),
            (Request::Go, "rule") => {
                self.go.rule = match value {
                    "scaled" => VelocityRule::Scaled,
                    "support-leg" => VelocityRule::SupportLeg,
                    _ => {
                        return Err(bad(
                            key,
                            format!("'{value}' is not one of scaled, support-leg"),
                        ));
                    }
                }
            }
            (Request::Go, "ramp") => self.go.ramp = Some(number(key, value, 1e-4, 1.0)?),
            (Request::Go, "pace") => self.go.pace = number(key, value, 0.2, 1.5)?,
            (Request::Stop, _) => {
                return Err(Error::UnknownKey {
                    field: format!("transition.{key}"),
                    allowed: stop_keys.into(),
                });
            }
            (Request::Go, _) => {
                return Err(Error::UnknownKey {
                    field: format!("transition.{key}"),
                    allowed: go_keys.into(),
                });
            }
        }
        Ok(())
    }
}
