//! Frame-time statistics for measuring the app (`MOIT_APP_FRAME_LOG=1`, see `main.rs`).

use std::time::Instant;

/// Frame-time statistics over windows of about [`FrameLog::WINDOW`] seconds, logged to
/// stderr when `MOIT_APP_FRAME_LOG=1` (one line per window, see [`FrameLog::line`]).
///
/// A frame's time is the wall time from its start to the next frame's start, so it holds
/// everything: `ui()`, eframe's tessellation and paint, and the wait for the renderer and
/// presentation (with a software renderer, most of it). Gaps after a frame that asked for
/// no next frame (paused, ended) are idle time, not frame time, and are left out.
pub(crate) struct FrameLog {
    last_frame: Option<Instant>,
    /// Whether the last frame asked for the next one (the run was going).
    last_continuous: bool,
    window_start: Instant,
    /// Frame times (seconds) and `ui()` times of this window.
    dts: Vec<f64>,
    uis: Vec<f64>,
    /// eframe's CPU time of the previous frame (ui, tessellation, paint; not the wait
    /// for presentation), summed.
    cpu_sum: f64,
    cpu_frames: u32,
    /// CPU time of the whole process (all threads, the renderer's too) at the window start.
    process_cpu_start: Option<f64>,
}

/// Mean, median and 95th percentile (nearest rank) of `xs`, which it sorts; `None` when
/// empty.
fn summary(xs: &mut [f64]) -> Option<(f64, f64, f64)> {
    if xs.is_empty() {
        return None;
    }
    xs.sort_by(f64::total_cmp);
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    let rank = |q: f64| xs[((q * xs.len() as f64).ceil() as usize).clamp(1, xs.len()) - 1];
    Some((mean, rank(0.5), rank(0.95)))
}

/// CPU time (user + system, seconds) used so far by all threads of this process, from
/// `/proc/self/stat` (Linux; `None` elsewhere). Its fields 14 and 15 count in units of
/// `USER_HZ`, which Linux fixes at 100 for this interface.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: skip past it.
    let rest = &stat[stat.rfind(')')? + 1..];
    let mut fields = rest.split_whitespace().skip(11);
    let utime: f64 = fields.next()?.parse().ok()?;
    let stime: f64 = fields.next()?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

impl FrameLog {
    /// Seconds of frames per logged line.
    const WINDOW: f64 = 2.0;

    pub(crate) fn from_env() -> Option<Self> {
        (std::env::var("MOIT_APP_FRAME_LOG").as_deref() == Ok("1")).then(|| Self {
            last_frame: None,
            last_continuous: false,
            window_start: Instant::now(),
            dts: Vec::new(),
            uis: Vec::new(),
            cpu_sum: 0.0,
            cpu_frames: 0,
            process_cpu_start: process_cpu_seconds(),
        })
    }

    pub(crate) fn cpu(&mut self, seconds: Option<f32>) {
        if let Some(s) = seconds {
            self.cpu_sum += f64::from(s);
            self.cpu_frames += 1;
        }
    }

    /// Record the frame that started at `frame_start`, whose `ui()` took `ui_seconds`;
    /// `continuous`: it asked for the next frame right away.
    pub(crate) fn frame(&mut self, frame_start: Instant, ui_seconds: f64, continuous: bool) {
        if let Some(last) = self.last_frame
            && self.last_continuous
        {
            self.dts
                .push(frame_start.duration_since(last).as_secs_f64());
            self.uis.push(ui_seconds);
        }
        self.last_frame = Some(frame_start);
        self.last_continuous = continuous;
        let elapsed = self.window_start.elapsed().as_secs_f64();
        if elapsed < Self::WINDOW {
            return;
        }
        if let Some(line) = self.line() {
            eprintln!("{line}");
        }
        self.dts.clear();
        self.uis.clear();
        self.cpu_sum = 0.0;
        self.cpu_frames = 0;
        self.window_start = Instant::now();
        self.process_cpu_start = process_cpu_seconds();
    }

    /// The window's summary, e.g. `moit-app: 120 frames: frame time mean 16.9 ms, p50
    /// 16.7 ms, p95 18.4 ms (59.2 fps); ui() mean 1.10 ms, p95 1.52 ms; eframe cpu 4.05
    /// ms; process cpu 24.1 ms/frame (1.43 cores)`.
    fn line(&mut self) -> Option<String> {
        let n = self.dts.len();
        let total: f64 = self.dts.iter().sum();
        let (mean, p50, p95) = summary(&mut self.dts)?;
        let (ui_mean, _, ui_p95) = summary(&mut self.uis)?;
        let mut line = format!(
            "moit-app: {n} frames: frame time mean {:.1} ms, p50 {:.1} ms, p95 {:.1} ms ({:.1} fps); ui() mean {:.2} ms, p95 {:.2} ms",
            1e3 * mean,
            1e3 * p50,
            1e3 * p95,
            n as f64 / total.max(1e-9),
            1e3 * ui_mean,
            1e3 * ui_p95,
        );
        if self.cpu_frames > 0 {
            let cpu = 1e3 * self.cpu_sum / f64::from(self.cpu_frames);
            line.push_str(&format!("; eframe cpu {cpu:.2} ms"));
        }
        if let (Some(start), Some(now)) = (self.process_cpu_start, process_cpu_seconds()) {
            let used = now - start;
            let wall = self.window_start.elapsed().as_secs_f64();
            line.push_str(&format!(
                "; process cpu {:.1} ms/frame ({:.2} cores)",
                1e3 * used / n as f64,
                used / wall.max(1e-9)
            ));
        }
        Some(line)
    }
}
