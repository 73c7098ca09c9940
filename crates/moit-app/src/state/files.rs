//! Writing the run out: the scenario as TOML, the trace as CSV, and a walker's journey
//! across its switches as CSV (the core's one layout for walking and standing).

use moit_core::hybrid::Mode;
use moit_core::transition::write_rows_csv;

use super::AppState;

impl AppState {
    /// Write the trace as CSV (the core's `Trace::write_csv`, with an energy column when
    /// the model has one). A walker's trace starts at its last switch (one state layout
    /// per file); its journey across the switches goes beside it, to
    /// [`AppState::journey_path`] (the core's `write_rows_csv`).
    pub fn export_csv(&mut self, path: &str) -> Result<(), String> {
        let path = path.trim();
        let result = if path.is_empty() {
            Err("could not export: no path given".to_string())
        } else {
            self.write_trace(path)
                .map_err(|e| format!("could not export {path}: {e}"))
                .and_then(|()| self.write_journey(path))
        };
        match &result {
            Ok(journey) => {
                self.error = None;
                let mut notice = format!("exported {} rows to {path}", self.trace.rows.len() + 1);
                if let Some(j) = journey {
                    notice += &format!(", the journey to {j}");
                }
                self.notice = Some(notice);
            }
            Err(message) => self.error = Some(message.clone()),
        }
        result.map(|_| ())
    }

    /// Where the journey of a walker goes when the trace goes to `path`:
    /// `<path without .csv>-journey.csv`.
    pub fn journey_path(path: &str) -> String {
        let stem = path.trim().strip_suffix(".csv").unwrap_or(path.trim());
        format!("{stem}-journey.csv")
    }

    /// Write the journey (walkers only); its path, if written.
    fn write_journey(&mut self, path: &str) -> Result<Option<String>, String> {
        if !self.can_switch() {
            return Ok(None);
        }
        let out = Self::journey_path(path);
        let rows = self.journey.make_contiguous();
        std::fs::File::create(&out)
            .and_then(|f| write_rows_csv(std::io::BufWriter::new(f), rows))
            .map_err(|e| format!("could not export {out}: {e}"))?;
        Ok(Some(out))
    }

    fn write_trace(&self, path: &str) -> std::io::Result<()> {
        let mut trace = self.trace.clone();
        let sim = self.run.sim();
        trace.close(sim);
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let model = self.model();
        let energy = |m: Mode, x: &[f64]| model.energy(m, x);
        let has_energy = model.energy(sim.mode(), sim.state()).is_some();
        trace.write_csv(file, has_energy.then_some(&energy as _))
    }

    /// Write the scenario (with the current parameters) as TOML to `path`.
    pub fn save(&mut self, path: &str) -> Result<(), String> {
        let path = path.trim();
        let result = if path.is_empty() {
            Err("could not save: no path given".to_string())
        } else {
            std::fs::write(path, self.scenario.to_toml())
                .map_err(|e| format!("could not save {path}: {e}"))
        };
        match &result {
            Ok(()) => {
                self.error = None;
                self.notice = Some(format!("saved {path}"));
            }
            Err(message) => self.error = Some(message.clone()),
        }
        result
    }
}
