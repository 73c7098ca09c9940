//! `moit merge a.csv b.csv ... -o all.csv`: join the shard files of a sweep into the rows
//! of the unsharded run.
//!
//! ```text
//!   every file: the same header, rows sorted by index (as `moit sweep` writes them),
//!               complete (no OUT.part, no partial last line)
//!   output:     the rows of all files sorted by index (a k-way merge: memory is one row
//!               per file); an index in several files is kept once if the rows are
//!               identical, else an error; a gap in the indices is an error unless
//!               --partial
//! ```

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;

use crate::common::OutputFile;
use crate::output::AtomicFile;

/// Arguments of `moit merge`.
#[derive(Debug, Args)]
#[command(after_help = "Example:\n  moit merge part-*.csv -o sweep.csv")]
pub struct MergeArgs {
    /// The shard files (from `moit sweep --shard K/N`).
    #[arg(value_name = "FILE", required = true)]
    pub files: Vec<PathBuf>,

    /// The merged CSV file.
    #[command(flatten)]
    pub output: OutputFile,

    /// Allow gaps in the indices (merging only some of the shards).
    #[arg(long)]
    pub partial: bool,
}

/// One input: its next row.
struct Input {
    path: PathBuf,
    reader: BufReader<File>,
    line_no: usize,
    head: Option<(usize, String)>,
}

impl Input {
    fn open(path: &Path) -> anyhow::Result<(Self, String)> {
        let shown = path.display();
        if path.extension().is_some_and(|e| e == "part") {
            bail!(
                "{shown}: an unfinished sweep (finish it with `moit sweep ... --resume`, \
                 which renames it)"
            );
        }
        let file = File::open(path).with_context(|| format!("cannot read {shown}"))?;
        let mut input = Self {
            path: path.to_path_buf(),
            reader: BufReader::new(file),
            line_no: 0,
            head: None,
        };
        let header = input
            .line()?
            .with_context(|| format!("{shown}: empty (no header row)"))?;
        input.advance()?;
        Ok((input, header))
    }

    /// The next complete line, or `None` at the end.
    fn line(&mut self) -> anyhow::Result<Option<String>> {
        let shown = self.path.display();
        let mut line = String::new();
        let n = self
            .reader
            .read_line(&mut line)
            .with_context(|| format!("cannot read {shown}"))?;
        if n == 0 {
            return Ok(None);
        }
        self.line_no += 1;
        if !line.ends_with('\n') {
            bail!(
                "{shown} line {}: a partial row (an interrupted sweep? continue it with \
                 --resume)",
                self.line_no
            );
        }
        Ok(Some(line))
    }

    fn advance(&mut self) -> anyhow::Result<()> {
        let previous = self.head.as_ref().map(|(i, _)| *i);
        self.head = match self.line()? {
            None => None,
            Some(line) => {
                let shown = self.path.display();
                let index: usize = line
                    .split(',')
                    .next()
                    .and_then(|c| c.trim().parse().ok())
                    .with_context(|| {
                        format!(
                            "{shown} line {}: no point index in the first column",
                            self.line_no
                        )
                    })?;
                if previous.is_some_and(|p| index <= p) {
                    bail!(
                        "{shown} line {}: index {index} after {}: a sweep file has its rows \
                         sorted by index",
                        self.line_no,
                        previous.unwrap_or_default()
                    );
                }
                Some((index, line))
            }
        };
        Ok(())
    }
}

/// Merge `files` into `sink`; returns the number of rows written.
pub fn merge_into(files: &[PathBuf], partial: bool, sink: &mut dyn Write) -> anyhow::Result<usize> {
    let mut inputs = Vec::new();
    let mut header: Option<(String, PathBuf)> = None;
    for path in files {
        let (input, h) = Input::open(path)?;
        match &header {
            None => header = Some((h.clone(), path.clone())),
            Some((first, from)) if *first != h => bail!(
                "{}: its header differs from {}'s: not shards of one sweep ({} vs {})",
                path.display(),
                from.display(),
                h.trim_end(),
                first.trim_end()
            ),
            Some(_) => {}
        }
        inputs.push(input);
    }
    let Some((header, _)) = header else {
        bail!("no files to merge");
    };
    sink.write_all(header.as_bytes())?;
    let mut rows = 0;
    let mut expected = 0usize;
    while let Some(index) = inputs
        .iter()
        .filter_map(|i| i.head.as_ref().map(|h| h.0))
        .min()
    {
        if index != expected && !partial {
            bail!(
                "index {expected} is in none of the files (a shard missing? add --partial to \
                 merge only some shards)"
            );
        }
        let mut kept: Option<(String, PathBuf)> = None;
        for input in inputs.iter_mut() {
            if input.head.as_ref().is_some_and(|h| h.0 == index) {
                let (_, line) = input.head.take().unwrap_or_default();
                match &kept {
                    None => kept = Some((line, input.path.clone())),
                    Some((k, from)) if *k != line => bail!(
                        "index {index} differs between {} and {}: not the same sweep",
                        from.display(),
                        input.path.display()
                    ),
                    Some(_) => {}
                }
                input.advance()?;
            }
        }
        if let Some((line, _)) = kept {
            sink.write_all(line.as_bytes())?;
            rows += 1;
        }
        expected = index + 1;
    }
    Ok(rows)
}

/// `moit merge`.
pub fn execute(args: &MergeArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    // First pass: check everything, write nothing.
    let rows = merge_into(&args.files, args.partial, &mut std::io::sink())?;
    let file = AtomicFile::create(&args.output.output)?;
    let shown = args.output.output.display().to_string();
    file.commit(|w| {
        merge_into(&args.files, args.partial, w)
            .map(|_| ())
            .map_err(std::io::Error::other)
    })?;
    writeln!(out, "{shown}: {rows} rows from {} files", args.files.len())?;
    Ok(())
}
