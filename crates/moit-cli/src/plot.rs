//! `moit plot trace.csv [more.csv ...] --x COL --y COL [-o phase.png|phase.svg]`: phase
//! portraits and time series of trace files, overlaid, with the jumps marked. The drawing
//! is [`crate::figure`]'s.

use std::io::Write;
use std::path::PathBuf;

use anyhow::bail;
use clap::Args;

use crate::figure::{self, Format};

/// Arguments of `moit plot`.
#[derive(Debug, Args)]
#[command(after_help = "Examples:\n  \
                        moit run rimless-wheel -o wheel.csv && moit plot wheel.csv --x theta \
                        --y theta_dot -o phase.png\n  \
                        moit plot a.csv b.csv --x t --y q -o q.svg")]
pub struct PlotArgs {
    /// Trace CSV files (from `moit run -o`), overlaid in one plot.
    #[arg(value_name = "TRACE.CSV", required = true)]
    pub traces: Vec<PathBuf>,

    /// The column on the horizontal axis (e.g. t, theta).
    #[arg(long, value_name = "COL")]
    pub x: String,

    /// The column on the vertical axis (e.g. theta_dot).
    #[arg(long, value_name = "COL")]
    pub y: String,

    /// The image file, .png or .svg.
    #[arg(short, long, value_name = "FILE", default_value = "plot.png")]
    pub output: PathBuf,

    /// Image size in pixels, WIDTHxHEIGHT.
    #[arg(long, value_name = "WxH", default_value = "1024x768")]
    pub size: String,

    /// One unit the same length on both axes (a path in the plane, e.g. `--x x --y y`:
    /// a circle drawn round): the shorter range is widened about its centre.
    #[arg(long)]
    pub equal: bool,
}

/// Parse `WxH`.
pub fn parse_size(text: &str) -> anyhow::Result<(u32, u32)> {
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u32>().ok()?, h.trim().parse::<u32>().ok()?)));
    match parsed {
        Some((w, h)) if (64..=16384).contains(&w) && (64..=16384).contains(&h) => Ok((w, h)),
        _ => bail!("--size {text}: expected WIDTHxHEIGHT in pixels, each in [64, 16384]"),
    }
}

/// `moit plot`.
pub fn execute(args: &PlotArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    Format::of(&args.output, "-o")?;
    let size = parse_size(&args.size)?;
    let mut plot = figure::trace_plot(&args.traces, &args.x, &args.y)?;
    plot.equal = args.equal;
    figure::save(&args.output, "-o", size, &plot)?;
    let jumps: usize = plot.series.iter().map(|s| s.before.len()).sum();
    writeln!(
        out,
        "{}: {} vs {} from {} trace{} ({jumps} jumps marked{})",
        args.output.display(),
        args.y,
        args.x,
        plot.series.len(),
        if plot.series.len() == 1 { "" } else { "s" },
        if args.equal { ", equal axes" } else { "" }
    )?;
    Ok(())
}
