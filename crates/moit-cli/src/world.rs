//! `moit run`'s world frame for walkers (thesis 8.2.2 turning): the trace's `wx, wy, wz,
//! heading, sway` columns, the `--footprints` file, and the friction check (`--strict`);
//! and the fish's path columns `v, kappa` (thesis 8.4.1).
//!
//! ```text
//!   trace columns  … event, wx, wy, wz, heading, sway   the hip in the world (m, z up),
//!                  the heading ψ (rad, from +x towards +y), the sway α (rad)
//!   fish           … event, v, kappa   the path's speed v = c_v Σ q̇² (m/s) and curvature
//!                  κ = c_kappa Σ q (1/m) (Fish::speed_and_curvature; x, y, psi are states)
//!   --footprints   t, side, wx, wy, wz, heading, cx, cy, event(= footprint+)
//!                  one row per print (the start's stance foot, then each heel strike);
//!                  `moit plot t.csv f.csv --x wx --y wy` draws the path and the prints
//!                  (marked o, joined in stepping order)
//! ```

use std::io::Write;

use moit_core::models::Fish;
use moit_core::sim::Trace;
use moit_core::world::{Side, WorldColumns};

/// The fish's columns after the trace's own.
pub const FISH_COLUMNS: [&str; 2] = ["v", "kappa"];

/// The fish's `[v, kappa]` at every row of `trace` (the core's world law; the front only
/// tabulates it).
pub fn fish_rows(fish: &Fish, trace: &Trace) -> Vec<Vec<f64>> {
    trace
        .rows
        .iter()
        .map(|r| {
            let (v, kappa) = fish.speed_and_curvature(&r.x);
            vec![v, kappa]
        })
        .collect()
}

/// Append the columns `names` (one row of values per trace row) to a trace CSV written to
/// `csv` (one header line, then one line per row, as
/// [`moit_core::sim::Trace::write_csv_labelled`] writes it).
pub fn append_columns<R: AsRef<[f64]>>(
    csv: &[u8],
    names: &[&str],
    rows: &[R],
    w: &mut dyn Write,
) -> std::io::Result<()> {
    let text = String::from_utf8_lossy(csv);
    let mut lines = text.lines();
    if let Some(header) = lines.next() {
        writeln!(w, "{header},{}", names.join(","))?;
    }
    for (line, row) in lines.zip(rows) {
        write!(w, "{line}")?;
        for v in row.as_ref() {
            write!(w, ",{v:?}")?;
        }
        writeln!(w)?;
    }
    Ok(())
}

/// The footprints as CSV (the module's format).
pub fn write_footprints(world: &WorldColumns, w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "t,side,wx,wy,wz,heading,cx,cy,event")?;
    for f in world.tracker.footprints() {
        let side = match f.side {
            Side::Left => "left",
            Side::Right => "right",
        };
        writeln!(
            w,
            "{:?},{side},{:?},{:?},{:?},{:?},{:?},{:?},footprint+",
            f.t, f.print[0], f.print[1], f.print[2], f.psi, f.centre[0], f.centre[1]
        )?;
    }
    Ok(())
}
