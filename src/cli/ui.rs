//! Messages to the user on stderr, filtered by `--quiet` / `--verbose`.

use super::args::Global;
use std::io::Write;
use std::time::Instant;

/// Where informational output goes.
#[derive(Clone, Copy)]
pub(super) struct Ui {
    quiet: bool,
    verbose: bool,
    start: Instant,
    /// Progress bars and spinners may be drawn (off for work on a second thread, which
    /// must not fight the first for the terminal line).
    bars: bool,
}

impl Ui {
    pub(super) fn new(g: &Global) -> Ui {
        Ui {
            quiet: g.quiet,
            verbose: g.verbose,
            start: Instant::now(),
            bars: true,
        }
    }

    /// A status line (e.g. "wrote ./cart_pendulum_5"), unless `--quiet`.
    pub(super) fn info(&self, msg: &str) {
        if !self.quiet {
            let _ = writeln!(std::io::stderr().lock(), "pydy-gen: {msg}");
        }
    }

    /// A warning about the input (one line each, e.g. a model's
    /// [`warnings`](pydy::Model::warnings)): shown even with `--quiet`, which
    /// silences status, not doubts about the model.
    pub(super) fn warning(&self, msg: &str) {
        let _ = writeln!(std::io::stderr().lock(), "pydy-gen: {msg}");
    }

    /// A detail with the elapsed time, only with `--verbose`.
    pub(super) fn detail(&self, msg: &str) {
        if self.verbose {
            let ms = self.start.elapsed().as_secs_f64() * 1e3;
            let _ = writeln!(std::io::stderr().lock(), "pydy-gen: [{ms:9.1} ms] {msg}");
        }
    }

    /// The same messages without progress bars or spinners: for work that runs beside
    /// other work that shows its progress.
    pub(super) fn without_progress(&self) -> Ui {
        Ui {
            bars: false,
            ..*self
        }
    }

    /// Whether progress indicators may be drawn: stderr is a terminal and not `--quiet`.
    /// Piped or redirected output never carries them.
    fn interactive(&self) -> bool {
        use std::io::IsTerminal as _;
        self.bars && !self.quiet && std::io::stderr().is_terminal()
    }

    /// A spinner with `msg` while long work runs (hidden when not interactive); finish it
    /// with `finish_and_clear`.
    pub(super) fn spinner(&self, msg: &str) -> indicatif::ProgressBar {
        if !self.interactive() {
            return indicatif::ProgressBar::hidden();
        }
        let pb = indicatif::ProgressBar::new_spinner();
        pb.set_message(msg.to_string());
        pb.enable_steady_tick(std::time::Duration::from_millis(100));
        pb
    }

    /// A progress bar over `len` steps (hidden when not interactive).
    pub(super) fn bar(&self, len: u64, msg: &str) -> indicatif::ProgressBar {
        if !self.interactive() {
            return indicatif::ProgressBar::hidden();
        }
        let pb = indicatif::ProgressBar::new(len);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({eta})")
        {
            pb.set_style(style.progress_chars("=> "));
        }
        pb.set_message(msg.to_string());
        pb
    }

    /// Encode the GIF animation of `traj` at 30 frames per simulated second, with a progress
    /// bar. Returns the number of frames.
    pub(super) fn progress_gif(
        &self,
        path: &std::path::Path,
        traj: &pydy::Trajectory,
        geometry: &impl pydy::viz::SceneGeometry,
    ) -> anyhow::Result<usize> {
        use anyhow::Context as _;
        use pydy::viz::animate;
        let shown = super::output::shown(path);
        let opts = animate::AnimationOptions::default();
        let scene = animate::animation_scene(traj, geometry, opts.fps)
            .with_context(|| format!("--animate {shown}"))?;
        let total = scene.frames.len();
        let pb = self.bar(total as u64, "encoding GIF");
        let r = animate::write_gif_with_progress(path, &scene, &opts, |done, _| {
            pb.set_position(done as u64)
        });
        pb.finish_and_clear();
        r.with_context(|| format!("--animate {shown}"))?;
        Ok(total)
    }
}
