//! Continuing an interrupted sweep: the `.part` file it streams to, and the check that
//! an existing file holds this sweep's first rows.
//!
//! ```text
//!   --resume   continue OUT.part, or a complete or truncated OUT (moved to OUT.part):
//!              the header must match and the rows be the slice's first points in
//!              order; a partial last line is cut off
//!   no resume  an OUT.part left from an interrupted sweep is an error (add --resume)
//! ```

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use super::{Shard, Sweep};
use crate::output::num;

/// The file a sweep streams to until it is complete.
pub fn part_path(output: &Path) -> PathBuf {
    let mut name = output.file_name().unwrap_or_default().to_os_string();
    name.push(".part");
    output.with_file_name(name)
}

/// What an existing file holds: how many of this sweep's rows, up to which byte.
pub(super) struct Existing {
    /// Rows of this sweep in the file.
    pub(super) rows: usize,
    /// Bytes up to the end of the last complete row.
    pub(super) valid_len: u64,
    /// Whether the file has the header.
    pub(super) header_ok: bool,
}

/// Read a file of this sweep: the header must match, the rows must be the slice's first
/// points in order with the varied values of this grid; a partial last line is dropped.
fn scan(path: &Path, sweep: &Sweep, shard: Shard) -> anyhow::Result<Existing> {
    let shown = path.display();
    let file = File::open(path).with_context(|| format!("--resume: cannot read {shown}"))?;
    let mut reader = BufReader::new(file);
    let header = sweep.header_line();
    let keys = sweep.points.keys.len();
    let count = shard.count(sweep.points.len());
    let mut line = Vec::new();
    let mut offset = 0u64;
    let mut rows = 0usize;
    let mut header_ok = false;
    let mut line_no = 0usize;
    loop {
        line.clear();
        let n = reader
            .read_until(b'\n', &mut line)
            .with_context(|| format!("--resume: cannot read {shown}"))?;
        if n == 0 || line.last() != Some(&b'\n') {
            // End of file, or a partial last line (a write cut short): dropped.
            break;
        }
        line_no += 1;
        let text = String::from_utf8_lossy(&line);
        if !header_ok {
            if text != header {
                bail!(
                    "--resume: {shown} is not a file of this sweep: its header is {} but \
                     this command writes {} (use another -o, or delete the file)",
                    text.trim_end(),
                    header.trim_end()
                );
            }
            header_ok = true;
        } else {
            if rows >= count {
                bail!("--resume: {shown} line {line_no}: more rows than this sweep has ({count})");
            }
            let expected = shard.index(rows);
            let cells: Vec<&str> = text.trim_end().splitn(keys + 2, ',').collect();
            let values = sweep.points.values(expected);
            let same = cells.len() == keys + 2
                && cells[0] == expected.to_string()
                && values.iter().zip(&cells[1..]).all(|(v, c)| num(*v) == *c);
            if !same {
                bail!(
                    "--resume: {shown} line {line_no} is not point {expected} of this sweep \
                     (a different grid or --shard? use another -o, or delete the file)"
                );
            }
            rows += 1;
        }
        offset += n as u64;
    }
    Ok(Existing {
        rows,
        valid_len: offset,
        header_ok,
    })
}

/// The file to continue, if any: with `resume`, OUT.part, or else OUT (moved to
/// OUT.part); without, an error when an OUT.part is left over.
pub(super) fn existing(
    resume: bool,
    output: &Path,
    part: &Path,
    sweep: &Sweep,
    shard: Shard,
) -> anyhow::Result<Option<Existing>> {
    let shown = output.display();
    if !resume {
        if part.exists() {
            bail!(
                "output {shown}: {} is left from an interrupted sweep: add --resume to \
                 continue it, or delete it",
                part.display()
            );
        }
        return Ok(None);
    }
    if part.exists() {
        Ok(Some(scan(part, sweep, shard)?))
    } else if output.exists() {
        let e = scan(output, sweep, shard)?;
        std::fs::rename(output, part)
            .with_context(|| format!("--resume: cannot move {shown} to {}", part.display()))?;
        Ok(Some(e))
    } else {
        Ok(None)
    }
}

/// Open OUT.part to append after the rows kept (cutting a partial last line), or create it.
pub(super) fn open_part(
    existing: Option<&Existing>,
    output: &Path,
    part: &Path,
) -> anyhow::Result<File> {
    match existing {
        Some(e) => {
            let mut f = OpenOptions::new()
                .write(true)
                .open(part)
                .with_context(|| format!("output {}: cannot open", part.display()))?;
            f.set_len(e.valid_len)
                .and_then(|()| f.seek(SeekFrom::End(0)).map(|_| ()))
                .with_context(|| format!("output {}: cannot repair", part.display()))?;
            Ok(f)
        }
        None => File::create(part).with_context(|| {
            format!(
                "output {}: cannot create {} (is the directory writable?)",
                output.display(),
                part.display()
            )
        }),
    }
}
