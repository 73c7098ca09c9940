//! Where output goes: nowhere, stdout (`-o -`), or a file written atomically; and how
//! numbers and rows are written ([`g6`] for summaries, [`num`] and [`csv_line`] for CSV).
//!
//! A file is written to a temporary file in the same directory and renamed over the
//! target only when everything has been written and flushed, so a failed or interrupted
//! run never leaves a partial file that looks complete. The temporary file is created
//! before the simulation starts, so an unwritable destination fails at once.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, ErrorKind, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

/// The destination of a trace.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// No trace file.
    None,
    /// Standard output (`-o -`).
    Stdout,
    /// A file path.
    File(PathBuf),
}

impl Target {
    /// From an `-o` argument: absent, `-`, or a path.
    pub fn from_arg(arg: Option<&Path>) -> Self {
        match arg {
            None => Target::None,
            Some(p) if p.as_os_str() == "-" => Target::Stdout,
            Some(p) => Target::File(p.to_path_buf()),
        }
    }
}

/// A file that appears at its path only on [`AtomicFile::commit`]; dropped without a
/// commit, it leaves nothing behind.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    tmp_path: PathBuf,
    file: Option<File>,
}

impl AtomicFile {
    /// Create the temporary file `.NAME.PID.tmp` next to `path` (which checks that the
    /// destination is writable).
    pub fn create(path: &Path) -> anyhow::Result<Self> {
        let shown = path.display();
        if path.is_dir() {
            bail!("output {shown}: is a directory");
        }
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let file_name = path
            .file_name()
            .with_context(|| format!("output {shown}: not a file name"))?
            .to_string_lossy();
        let pid = std::process::id();
        let mut attempt = 0u32;
        loop {
            let tmp_path = dir.join(format!(".{file_name}.{pid}.{attempt}.tmp"));
            // Like `File::create`: mode 0o666 less the umask.
            match OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp_path)
            {
                Ok(file) => {
                    return Ok(Self {
                        path: path.to_path_buf(),
                        tmp_path,
                        file: Some(file),
                    });
                }
                Err(e) if e.kind() == ErrorKind::AlreadyExists && attempt < 100 => attempt += 1,
                Err(e) => bail!(
                    "output {shown}: cannot create a file in {}: {e}",
                    dir.display()
                ),
            }
        }
    }

    /// The destination path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Write the content with `write` (buffered), flush it to disk and rename the file
    /// into place. On any error the temporary file is removed and the target untouched.
    pub fn commit(
        mut self,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> anyhow::Result<()> {
        let shown = self.path.display().to_string();
        let file = self
            .file
            .take()
            .with_context(|| format!("output {shown}: already written"))?;
        let mut w = BufWriter::new(file);
        write(&mut w)
            .and_then(|()| w.flush())
            .with_context(|| format!("output {shown}: write failed"))?;
        let file = w
            .into_inner()
            .map_err(|e| anyhow::anyhow!("output {shown}: write failed: {}", e.error()))?;
        file.sync_all()
            .with_context(|| format!("output {shown}: sync failed"))?;
        drop(file);
        std::fs::rename(&self.tmp_path, &self.path)
            .with_context(|| format!("output {shown}: cannot rename into place"))?;
        // Renamed: nothing left to clean up.
        self.tmp_path = PathBuf::new();
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        self.file = None;
        if !self.tmp_path.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.tmp_path);
        }
    }
}

/// Whether the error is a closed pipe on stdout (the reader stopped early).
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// A number in Rust's shortest round-trip form (so a value read back is bit-identical).
pub fn num(v: f64) -> String {
    v.to_string()
}

/// Cells as one CSV line, quoted where needed.
pub fn csv_line<S: AsRef<str>>(cells: &[S]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing to memory cannot fail.
    let _ = w.write_record(cells.iter().map(|c| c.as_ref()));
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// A number with about 6 significant digits (like C's `%g`), for the summary. The CSV
/// keeps full precision.
pub fn g6(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { x.to_string() };
    }
    let exp = x.abs().log10().floor() as i32;
    if (-4..6).contains(&exp) {
        let decimals = (5 - exp).max(0) as usize;
        let s = format!("{x:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        if s == "-0" { "0".into() } else { s }
    } else {
        let s = format!("{x:.5e}");
        match s.split_once('e') {
            Some((mant, e)) => {
                let mant = if mant.contains('.') {
                    mant.trim_end_matches('0').trim_end_matches('.')
                } else {
                    mant
                };
                format!("{mant}e{e}")
            }
            None => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g6_formats_like_percent_g() {
        assert_eq!(g6(0.0), "0");
        assert_eq!(g6(49.05), "49.05");
        assert_eq!(g6(9.091367218282862), "9.09137");
        assert_eq!(g6(-1.5e-12), "-1.5e-12");
        assert_eq!(g6(1234567.0), "1.23457e6");
        assert_eq!(g6(0.000123456789), "0.000123457");
        assert_eq!(g6(100000.0), "100000");
    }

    #[test]
    fn csv_lines_quote_what_needs_it() {
        assert_eq!(csv_line(&["a", "b,c"]), "a,\"b,c\"\n");
    }

    #[test]
    fn a_failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        let f = AtomicFile::create(&path).unwrap();
        let err = f
            .commit(|w| {
                w.write_all(b"t,mode\n")?;
                Err(std::io::Error::other("boom"))
            })
            .unwrap_err();
        assert!(format!("{err:#}").contains("boom"));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn a_commit_replaces_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        std::fs::write(&path, "old").unwrap();
        AtomicFile::create(&path)
            .unwrap()
            .commit(|w| w.write_all(b"new\n"))
            .unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn dropping_without_commit_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        drop(AtomicFile::create(&dir.path().join("x.csv")).unwrap());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
