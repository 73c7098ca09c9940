//! Stop and Walk on a walker (thesis 7.3): the requests the buttons make of the
//! [`Switcher`](moit_core::transition::Switcher), what the app does when one is performed
//! (the plots that assume one state layout start again) or refused (the message shows and
//! the run goes on), and the support leg's journey across the switches.

use std::collections::VecDeque;

use moit_core::transition::{JourneyRow, Primitive, Request, Switch};

use super::history::push_bounded;
use super::{AppState, JOURNEY};

impl AppState {
    /// Whether the model can stop and walk again (a walker, run under a switcher).
    pub fn can_switch(&self) -> bool {
        self.run.switcher().is_some()
    }

    /// Walking or standing (a model without a switcher walks, rolls or bounces: `Walk`).
    pub fn primitive(&self) -> Primitive {
        self.run.primitive()
    }

    /// The request waiting for its event (the next heel strike, the next mid-stance).
    pub fn waiting(&self) -> Option<Request> {
        self.waiting_since().map(|(request, _)| request)
    }

    /// The request waiting and the time from which it fires at its next event (a
    /// scenario's `stop@3` waits for 3 s before it waits for a heel strike).
    pub fn waiting_since(&self) -> Option<(Request, f64)> {
        self.run
            .switcher()
            .and_then(|s| s.waiting().next().map(|p| (p.request, p.after)))
    }

    /// The transitions performed since the run started.
    pub fn switches(&self) -> &[Switch] {
        self.run.switcher().map_or(&[], |s| s.switches())
    }

    /// The requests refused (and why) since the run started.
    pub fn transition_messages(&self) -> &[String] {
        self.run.switcher().map_or(&[], |s| s.messages())
    }

    /// The support leg's journey, oldest first: the core's rows (walking and standing in
    /// one layout), the last [`JOURNEY`] of them.
    pub fn journey(&self) -> &VecDeque<JourneyRow> {
        &self.journey
    }

    /// Stop at the next heel strike (the Stop button). An error (kept for display) when
    /// the model cannot stop, or does not walk now; the run goes on either way.
    pub fn request_stop(&mut self) -> Result<(), String> {
        self.request(Request::Stop)
    }

    /// Walk again at the next mid-stance moving forward (the Walk button); an error
    /// (kept for display) when the model is not standing.
    pub fn request_walk(&mut self) -> Result<(), String> {
        self.request(Request::Go)
    }

    /// Why `request` cannot be made now (`None`: it can).
    pub fn request_blocked(&self, request: Request) -> Option<String> {
        let (now, wanted) = match request {
            Request::Stop => (Primitive::Walk, "walking"),
            Request::Go => (Primitive::Stand, "standing"),
        };
        if !self.can_switch() {
            Some(format!(
                "model '{}' has no legs to stand on",
                self.model_kind()
            ))
        } else if self.outcome.is_some() {
            Some("the run has ended (reset first)".into())
        } else if self.primitive() != now {
            Some(format!("only while {wanted}"))
        } else if self.waiting() == Some(request) {
            Some(format!("a {} is waiting for its event", request.name()))
        } else {
            None
        }
    }

    fn request(&mut self, request: Request) -> Result<(), String> {
        if let Some(why) = self.request_blocked(request) {
            let message = format!("cannot {}: {why}", request.name());
            self.error = Some(message.clone());
            return Err(message);
        }
        let t = self.time();
        if let Some(s) = self.run.switcher_mut() {
            // The core's default settings: a stop converges by the fast schedule, a go
            // winds the wobble up to the gait's pace and walks under its speed action.
            s.request(request, t);
        }
        self.error = None;
        self.notice = Some(match request {
            Request::Stop => format!("stop at the next heel strike after t = {t:.3} s"),
            Request::Go => format!("walk at the next mid-stance after t = {t:.3} s"),
        });
        Ok(())
    }

    /// After a tick: drain the journey, show new refusals, and when the switcher switched
    /// primitive start the plots that assume one layout again. `events_before_tick` is
    /// the running simulation's event count before the tick and `new_events` the events
    /// the tick saw (of both primitives when it switched). Returns whether it switched.
    pub(super) fn after_switches(&mut self, events_before_tick: usize, new_events: usize) -> bool {
        let journey = &mut self.journey;
        self.run
            .drain_journey(&mut |row| push_bounded(journey, row, JOURNEY));
        // The count carries on when the switcher replaced its simulation (a switch, or
        // the stance wound up for a walk): the old one's events before the tick and in
        // it, less the new one's.
        let events_now = self.run.sim().events();
        if events_now != events_before_tick + new_events {
            self.events_before =
                (self.events_before + events_before_tick + new_events).saturating_sub(events_now);
        }
        let Some(s) = self.run.switcher() else {
            return false;
        };
        let (switches, messages) = (s.switches().len(), s.messages().len());
        if messages > self.messages_seen {
            self.error = s.messages().last().cloned();
            self.messages_seen = messages;
        }
        if switches == self.switches_seen {
            return false;
        }
        let performed = s
            .switches()
            .last()
            .map(|w| format!("{} at t = {:.3} s: {}", w.request.name(), w.t, w.detail));
        self.switches_seen = switches;
        self.notice = performed;
        self.clear_plots();
        true
    }
}
