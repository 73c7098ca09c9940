//! `moit run`'s world frame for walkers (thesis 8.2.2 turning): the trace's `wx, wy, wz,
//! heading, sway` columns, the `--footprints` file, and the friction check (`--strict`).
//!
//! ```text
//!   trace columns  … event, wx, wy, wz, heading, sway   the hip in the world (m, z up),
//!                  the heading ψ (rad, from +x towards +y), the sway α (rad)
//!   --footprints   t, side, wx, wy, wz, heading, cx, cy, event(= footprint+)
//!                  one row per print (the start's stance foot, then each heel strike);
//!                  `moit plot t.csv f.csv --x wx --y wy` draws the path and the prints
//!                  (marked o, joined in stepping order)
//! ```

use std::io::Write;

use moit_core::world::{Side, WORLD_COLUMNS, WorldColumns};

/// Append the world columns to a trace CSV written to `csv` (one header line, then one
/// line per row, as [`moit_core::sim::Trace::write_csv_labelled`] writes it).
pub fn append_columns(csv: &[u8], world: &WorldColumns, w: &mut dyn Write) -> std::io::Result<()> {
    let text = String::from_utf8_lossy(csv);
    let mut lines = text.lines();
    if let Some(header) = lines.next() {
        writeln!(w, "{header},{}", WORLD_COLUMNS.join(","))?;
    }
    for (line, row) in lines.zip(&world.rows) {
        write!(w, "{line}")?;
        for v in row {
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
