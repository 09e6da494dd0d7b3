//! Progress of a run, drawn on the wall clock (not only at output times): simulated
//! time out of the end time, the step and the limit that set it, steps per second, wall
//! time and an ETA from the recent rate; the particle count of a run with particles and
//! the liquid-volume drift of a run with an interface. An indicatif bar on a terminal,
//! plain lines in a pipe.

use std::collections::VecDeque;
use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::args::ProgressMode;
use sluice::Simulation;

/// How often the bar is redrawn.
const BAR_EVERY: Duration = Duration::from_millis(100);
/// How often a line is printed between output times.
const LINE_EVERY: Duration = Duration::from_secs(5);
/// How far back the rate of the ETA looks: long enough to smooth the step's jitter,
/// short enough to follow a run whose step shrinks as it goes.
const RATE_WINDOW: Duration = Duration::from_secs(20);

/// Where progress goes.
enum Sink {
    Bar(ProgressBar),
    Lines,
    Off,
}

/// The progress of one run.
pub struct Reporter {
    sink: Sink,
    start: Instant,
    last_draw: Instant,
    /// (wall time, simulated time, steps) samples of the last [`RATE_WINDOW`].
    recent: VecDeque<(Instant, f64, u64)>,
    /// The last output interval a line was printed in (line mode).
    interval: Option<u64>,
}

/// A duration as `1h02m03s`, `2m03s` or `3.4s`.
pub fn human(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 60.0 {
        return format!("{s:.1}s");
    }
    let s = s.round() as u64;
    let (h, m, s) = (s / 3600, s / 60 % 60, s % 60);
    if h > 0 {
        format!("{h}h{m:02}m{s:02}s")
    } else {
        format!("{m}m{s:02}s")
    }
}

impl Reporter {
    /// A reporter in `mode` (`Auto`: a bar if standard error is a terminal).
    pub fn new(mode: ProgressMode) -> Reporter {
        let sink = match mode {
            ProgressMode::Off => Sink::Off,
            ProgressMode::Lines => Sink::Lines,
            ProgressMode::Auto if !std::io::stderr().is_terminal() => Sink::Lines,
            ProgressMode::Auto => Sink::Bar(bar(ProgressDrawTarget::stderr())),
            // Drawn through a terminal-like target, so that it is drawn whatever
            // standard error is (a file, a pipe, a test's buffer).
            ProgressMode::Bar => Sink::Bar(bar(ProgressDrawTarget::term_like(Box::new(
                console::Term::stderr(),
            )))),
        };
        let now = Instant::now();
        Reporter {
            sink,
            start: now,
            last_draw: now,
            recent: VecDeque::new(),
            interval: None,
        }
    }

    /// After each step: draws at the first step, then when its period has passed; in
    /// line mode also when the run enters another output interval.
    pub fn step(&mut self, sim: &Simulation) {
        let every = match self.sink {
            Sink::Bar(_) => BAR_EVERY,
            Sink::Lines => LINE_EVERY,
            Sink::Off => return,
        };
        let interval = (sim.time() / sim.scene().output.interval * (1.0 + 1e-12)) as u64;
        let crossed = matches!(self.sink, Sink::Lines) && self.interval != Some(interval);
        if crossed || self.recent.is_empty() || self.last_draw.elapsed() >= every {
            self.interval = Some(interval);
            self.draw(sim);
        }
    }

    /// At the end of the run: the last line, or the bar removed (before the summary).
    pub fn finish(&mut self, sim: &Simulation) {
        match &self.sink {
            Sink::Bar(b) => b.finish_and_clear(),
            // The last line, unless the last one printed is of this time already.
            Sink::Lines if self.recent.back().map(|r| r.1) != Some(sim.time()) => self.draw(sim),
            Sink::Lines | Sink::Off => {}
        }
    }

    fn draw(&mut self, sim: &Simulation) {
        let now = Instant::now();
        self.last_draw = now;
        let (t, end, steps) = (sim.time(), sim.scene().end_time, sim.steps());
        self.recent.push_back((now, t, steps));
        while self
            .recent
            .front()
            .is_some_and(|s| now - s.0 > RATE_WINDOW && self.recent.len() > 2)
        {
            self.recent.pop_front();
        }
        let line = status(sim, &self.recent, now - self.start);
        match &self.sink {
            Sink::Bar(b) => {
                b.set_position((t / end * 1000.0).clamp(0.0, 1000.0) as u64);
                b.set_message(line);
            }
            Sink::Lines => {
                let mut out = std::io::stdout();
                // A closed pipe (`| head`) loses the line, not the run.
                let _ = writeln!(out, "{line}");
                let _ = out.flush();
            }
            Sink::Off => {}
        }
    }
}

/// The bar, out of 1000 parts of the end time.
fn bar(target: ProgressDrawTarget) -> ProgressBar {
    let b = ProgressBar::with_draw_target(Some(1000), target);
    b.set_style(
        ProgressStyle::with_template("{bar:24.cyan/blue} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("█▌ "),
    );
    b
}

/// The status line of `sim`, `wall` into the run, with the rate of the `recent`
/// samples.
fn status(sim: &Simulation, recent: &VecDeque<(Instant, f64, u64)>, wall: Duration) -> String {
    let (t, end) = (sim.time(), sim.scene().end_time);
    let (dt, limit) = sim.last_step();
    let mut s = format!(
        "t = {t:.4} / {end} s ({:4.1} %)  dt {dt:.2e} s ({limit})",
        100.0 * t / end
    );
    let span = match (recent.front(), recent.back()) {
        (Some(a), Some(b)) => Some((a, b, (b.0 - a.0).as_secs_f64())).filter(|x| x.2 > 0.0),
        _ => None,
    };
    if let Some((a, b, span)) = span {
        s += &format!("  {:.0} steps/s", (b.2 - a.2) as f64 / span);
    }
    s += &format!("  wall {}", human(wall));
    match span.map(|(a, b, span)| (b.1 - a.1) / span) {
        Some(rate) if rate > 0.0 => {
            let eta = ((end - t) / rate).clamp(0.0, 1e9);
            s += &format!("  ETA {}", human(Duration::from_secs_f64(eta)));
        }
        _ => s += "  ETA --",
    }
    if let Some(d) = sim.dem() {
        s += &format!("  particles {}", d.particles().len());
    }
    if let Some(drift) = sim.volume_drift() {
        s += &format!("  volume drift {drift:+.1e}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_hours_minutes_and_seconds() {
        assert_eq!(human(Duration::from_secs_f64(3.44)), "3.4s");
        assert_eq!(human(Duration::from_secs(123)), "2m03s");
        assert_eq!(human(Duration::from_secs(3723)), "1h02m03s");
    }
}
