//! The images file of `moit graph --images FILE`: one row per cell with its samples'
//! targets, written as cells finish, so an interrupted graph resumes where it stopped and
//! shards of a cluster job array (`--shard K/N`) can be assembled by passing every
//! shard's file.
//!
//! ```text
//!   # moit graph images v1 | SIGNATURE          the grid, map, samples and scenario
//!   cell,targets
//!   0,c17                                     a cell id, or a sink name
//!   1,c17 c18 fall c18                        generalised: one target per sample
//! ```
//! A partial last line (the run was killed mid-write) is cut off before appending, so no
//! row is lost or duplicated; a file written for another signature is refused.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use moit_core::cellmap::{CellGrid, Sink, Target, target_id, target_of};

const MAGIC: &str = "# moit graph images v1 | ";

/// The rows read from images files: targets by cell.
pub type Rows = BTreeMap<usize, Vec<u32>>;

fn target_text(grid: &CellGrid, id: u32) -> String {
    match target_of(grid, id) {
        Target::Cell(c) => format!("c{c}"),
        Target::Sink(s) => s.name().to_string(),
    }
}

fn parse_target(grid: &CellGrid, text: &str) -> Option<u32> {
    if let Some(c) = text.strip_prefix('c') {
        let c: usize = c.parse().ok()?;
        return (c < grid.len()).then(|| target_id(grid, Target::Cell(c)));
    }
    Sink::ALL
        .iter()
        .find(|s| s.name() == text)
        .map(|s| target_id(grid, Target::Sink(*s)))
}

/// Read the rows of `path` (none if it does not exist), checking its signature, and cut
/// off a partial last line.
pub fn read(
    path: &Path,
    grid: &CellGrid,
    samples: usize,
    signature: &str,
    rows: &mut Rows,
) -> anyhow::Result<()> {
    let shown = path.display();
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let complete = match text.rfind('\n') {
        Some(end) => &text[..=end],
        None => "",
    };
    if complete.len() < text.len() {
        // A row cut short by an interruption: drop it, it is computed again.
        let f = OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("--images {shown}: cannot open"))?;
        f.set_len(complete.len() as u64)
            .with_context(|| format!("--images {shown}: cannot truncate"))?;
    }
    let mut lines = complete.lines();
    match lines.next() {
        None => return Ok(()),
        Some(first) if first == format!("{MAGIC}{signature}") => {}
        Some(first) => bail!(
            "--images {shown}: written for another graph ({}); expected {signature}",
            first.trim_start_matches(MAGIC)
        ),
    }
    for (k, line) in lines.enumerate().skip(1) {
        let bad = || {
            anyhow::anyhow!(
                "--images {shown}: line {}: not `cell,targets`: {line}",
                k + 2
            )
        };
        let (cell, targets) = line.split_once(',').ok_or_else(bad)?;
        let cell: usize = cell.parse().map_err(|_| bad())?;
        let ids: Option<Vec<u32>> = targets.split(' ').map(|t| parse_target(grid, t)).collect();
        let ids = ids.ok_or_else(bad)?;
        if cell >= grid.len() || ids.len() != samples {
            return Err(bad());
        }
        if let Some(old) = rows.insert(cell, ids.clone())
            && old != ids
        {
            bail!("--images {shown}: cell {cell} differs between files (not the same graph)");
        }
    }
    Ok(())
}

/// An images file open for appending rows.
pub struct Appender {
    file: File,
    path: PathBuf,
}

impl Appender {
    /// Open (creating it with its header when new or empty).
    pub fn open(path: &Path, signature: &str) -> anyhow::Result<Self> {
        let shown = path.display();
        let empty = std::fs::metadata(path)
            .map(|m| m.len() == 0)
            .unwrap_or(true);
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .with_context(|| format!("--images {shown}: cannot open for writing"))?;
        if empty {
            file.write_all(format!("{MAGIC}{signature}\ncell,targets\n").as_bytes())
                .with_context(|| format!("--images {shown}: write failed"))?;
        }
        Ok(Self {
            file,
            path: path.to_path_buf(),
        })
    }

    /// Append one cell's row (one write: an interruption loses at most this row).
    pub fn push(&mut self, grid: &CellGrid, cell: usize, ids: &[u32]) -> anyhow::Result<()> {
        let targets: Vec<String> = ids.iter().map(|&t| target_text(grid, t)).collect();
        self.file
            .write_all(format!("{cell},{}\n", targets.join(" ")).as_bytes())
            .with_context(|| format!("--images {}: write failed", self.path.display()))
    }
}
