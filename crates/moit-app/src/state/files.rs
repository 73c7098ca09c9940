//! Writing the run out: the scenario as TOML, the trace as CSV.

use moit_core::hybrid::Mode;

use super::AppState;

impl AppState {
    /// Write the trace as CSV (the core's `Trace::write_csv`, with an energy column when
    /// the model has one).
    pub fn export_csv(&mut self, path: &str) -> Result<(), String> {
        let path = path.trim();
        let result = if path.is_empty() {
            Err("could not export: no path given".to_string())
        } else {
            self.write_trace(path)
                .map_err(|e| format!("could not export {path}: {e}"))
        };
        match &result {
            Ok(()) => {
                self.error = None;
                self.notice = Some(format!(
                    "exported {} rows to {path}",
                    self.trace.rows.len() + 1
                ));
            }
            Err(message) => self.error = Some(message.clone()),
        }
        result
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
