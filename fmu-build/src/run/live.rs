//! The live view of a run paced in real time (ratatui over crossterm): theta_ref and theta, u
//! and eps against time as moving charts, the run's state, the link's health, elapsed and
//! remaining time, the FMUs' messages, and the keys: `s` (or Ctrl-C) stops the run at the
//! next communication point and keeps everything, `e` is the emergency stop (ESTOP, exit).
//! A thread of its own draws ten times a second, so the stepping thread only copies numbers.

use std::collections::VecDeque;
use std::sync::mpsc::{channel, Receiver};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use ratatui::backend::{Backend, CrosstermBackend};
use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
use ratatui::crossterm::terminal::{disable_raw_mode, enable_raw_mode, EnterAlternateScreen, LeaveAlternateScreen};
use ratatui::crossterm::{cursor, execute};
use ratatui::layout::{Constraint, Direction, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Borders, Chart, Dataset, GraphType, Paragraph};
use ratatui::{Frame, Terminal};

use super::record::Recorder;
use super::view::{column, Phase, View};
use super::{stop, STEP};
use crate::master::messages;

/// Seconds of history the charts show.
const WINDOW: f64 = 20.0;
/// Rows between two chart points (500 Hz rows, 50 Hz points).
const EVERY: usize = 10;

/// The columns the view shows: t, the four charted, then the link's health.
const SHOWN: [&str; 13] = [
    "t",
    "theta_ref",
    "theta",
    "u",
    "eps",
    "lateness",
    "late_steps",
    "sample_age",
    "rtt",
    "stale_steps",
    "lost_telemetry",
    "rig_rx_errors",
    "crc_errors",
];

/// What the drawing thread shows; written by the stepping thread.
#[derive(Default, Clone)]
struct Shared {
    label: String,
    run: (usize, usize),
    phase: Option<Phase>,
    n: usize,
    t: f64,
    started: Option<Instant>,
    series: [VecDeque<(f64, f64)>; 4],
    /// The latest values of `SHOWN`.
    latest: [f64; SHOWN.len()],
    resting: Option<(f64, f64, f64)>,
    /// While landing, the simulated time at which the landing ends.
    landing_until: Option<f64>,
    ended: Option<String>,
    log: VecDeque<String>,
    rows: usize,
    quit: bool,
}

/// The live view.
pub struct Live {
    shared: Arc<Mutex<Shared>>,
    thread: Option<JoinHandle<Vec<String>>>,
    /// It owns the process's terminal (not an in-memory one, as the benchmark's).
    owns_terminal: bool,
    /// Where `SHOWN` are in this run's rows.
    index: Option<[Option<usize>; SHOWN.len()]>,
}

fn restore_terminal() {
    let _ = disable_raw_mode();
    let _ = execute!(std::io::stdout(), LeaveAlternateScreen, cursor::Show);
}

impl Live {
    /// Takes the terminal (alternate screen, raw mode) and starts drawing.
    pub fn start(rig: bool) -> Result<Live, String> {
        enable_raw_mode().map_err(|e| format!("the live view cannot use this terminal: {e}"))?;
        if let Err(e) = execute!(std::io::stdout(), EnterAlternateScreen, cursor::Hide) {
            restore_terminal();
            return Err(format!("the live view cannot use this terminal: {e}"));
        }
        stop::on_emergency(Some(restore_terminal));
        let terminal = match Terminal::new(CrosstermBackend::new(std::io::stdout())) {
            Ok(t) => t,
            Err(e) => {
                restore_terminal();
                return Err(format!("the live view cannot use this terminal: {e}"));
            }
        };
        let (tx, rx) = channel();
        messages::capture(tx);
        Live::spawn(terminal, Some(rx), rig, true)
    }

    /// The same view drawing into an in-memory terminal of `width` x `height` (the benchmark
    /// measures its cost without a terminal); the FMUs' messages stay on stderr.
    pub fn in_memory(rig: bool, width: u16, height: u16) -> Result<Live, String> {
        let terminal = Terminal::new(ratatui::backend::TestBackend::new(width, height)).map_err(|e| e.to_string())?;
        Live::spawn(terminal, None, rig, false)
    }

    fn spawn<B: Backend + Send + 'static>(
        terminal: Terminal<B>,
        rx: Option<Receiver<String>>,
        rig: bool,
        owns_terminal: bool,
    ) -> Result<Live, String> {
        let shared = Arc::new(Mutex::new(Shared::default()));
        let s = shared.clone();
        let thread = std::thread::Builder::new()
            .name("live-view".into())
            .spawn(move || draw_loop(terminal, s, rx, rig, owns_terminal))
            .map_err(|e| format!("cannot start the live view: {e}"))?;
        Ok(Live { shared, thread: Some(thread), owns_terminal, index: None })
    }

    fn with(&self, f: impl FnOnce(&mut Shared)) {
        if let Ok(mut s) = self.shared.lock() {
            f(&mut s);
        }
    }
}

impl View for Live {
    fn run_started(&mut self, label: &str, n: usize, index: usize, total: usize) {
        self.index = None;
        self.with(|s| {
            s.label = label.to_string();
            s.run = (index + 1, total);
            s.phase = Some(Phase::Starting);
            s.n = n;
            s.t = 0.0;
            s.started = Some(Instant::now());
            s.series.iter_mut().for_each(VecDeque::clear);
            s.latest = [f64::NAN; SHOWN.len()];
            s.resting = None;
            s.landing_until = None;
            s.ended = None;
            s.rows = 0;
        });
    }

    fn row(&mut self, rec: &Recorder) {
        // The stepping thread only copies numbers (the drawing thread formats them); the
        // columns are looked up once per run.
        let index = *self.index.get_or_insert_with(|| SHOWN.map(|name| column(rec, name)));
        let values = index.map(|i| i.and_then(|i| rec.latest.get(i).copied()).unwrap_or(f64::NAN));
        let landing_until = rec.landing_until;
        self.with(|s| {
            s.phase = Some(if landing_until.is_some() { Phase::Landing } else { Phase::Running });
            s.landing_until = landing_until;
            s.rows += 1;
            s.t = values[0];
            s.latest = values;
            if s.rows % EVERY == 1 {
                let t = s.t;
                let points = [values[1].to_degrees(), values[2].to_degrees(), values[3], values[4].to_degrees()];
                for (series, v) in s.series.iter_mut().zip(points) {
                    series.push_back((t, v));
                    while series.front().is_some_and(|(t0, _)| *t0 < t - WINDOW) {
                        series.pop_front();
                    }
                }
            }
        });
    }

    fn resting(&mut self, waited: f64, theta: f64, rate: f64) {
        self.with(|s| {
            s.phase = Some(Phase::Resting);
            s.resting = Some((waited, theta, rate));
        });
    }

    fn run_ended(&mut self, why: Option<&str>, fault: bool) {
        self.with(|s| {
            s.phase = Some(if fault { Phase::Fault } else { Phase::Stopped });
            s.ended = Some(why.map_or("done".to_string(), str::to_string));
        });
    }

    fn close(&mut self) {
        self.with(|s| s.quit = true);
        // The drawing thread ends within its 100 ms poll; one stuck in a dead terminal is left
        // behind (the process is ending) rather than waited for.
        let thread = self.thread.take();
        let until = Instant::now() + Duration::from_secs(2);
        while thread.as_ref().is_some_and(|t| !t.is_finished()) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(10));
        }
        let log = thread.filter(|t| t.is_finished()).and_then(|t| t.join().ok()).unwrap_or_default();
        if !self.owns_terminal {
            return;
        }
        messages::release();
        stop::on_emergency(None);
        restore_terminal();
        // What the FMUs said during the run, kept for the terminal after the view closes.
        for line in log {
            super::console::err(&line);
        }
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        if self.thread.is_some() {
            self.close();
        }
    }
}

/// Draws ten times a second and reads the keys (from the process's terminal, when it owns
/// it) until told to quit; returns every message.
fn draw_loop<B: Backend>(
    mut terminal: Terminal<B>,
    shared: Arc<Mutex<Shared>>,
    rx: Option<Receiver<String>>,
    rig: bool,
    mut keys: bool,
) -> Vec<String> {
    let mut all = Vec::new();
    loop {
        for line in rx.iter().flat_map(|rx| rx.try_iter()) {
            all.push(line.clone());
            if let Ok(mut s) = shared.lock() {
                s.log.push_back(line);
                while s.log.len() > 50 {
                    s.log.pop_front();
                }
            }
        }
        // A copy under the lock, drawn outside it: the stepping thread never waits for a draw.
        let Some(snapshot) = shared.lock().ok().map(|s| s.clone()) else { return all };
        let quit = snapshot.quit;
        let drawn = terminal.draw(|f| draw(f, &snapshot, rig)).is_ok();
        if quit {
            return all;
        }
        // A terminal that is gone (SIGHUP: its window closed) cannot be read: crossterm's poll
        // spins for ever on a hung-up terminal.
        if !drawn || stop::requested() == Some(stop::Request::Signal("SIGHUP")) {
            keys = false;
        }
        if !keys {
            std::thread::sleep(Duration::from_millis(100));
            continue;
        }
        let ready = match event::poll(Duration::from_millis(100)) {
            Ok(ready) => ready,
            // The terminal is gone (its window closed: SIGHUP stops the run): stop reading
            // keys, and never spin on a dead terminal.
            Err(_) => {
                keys = false;
                false
            }
        };
        if ready {
            let key = match event::read() {
                Ok(Event::Key(k)) => k,
                Ok(_) => continue,
                // A hung-up terminal polls ready and fails every read: stop reading it.
                Err(_) => {
                    keys = false;
                    continue;
                }
            };
            {
                let k = key;
                if k.kind != KeyEventKind::Press {
                    continue;
                }
                let ctrl_c = k.code == KeyCode::Char('c') && k.modifiers.contains(KeyModifiers::CONTROL);
                match k.code {
                    KeyCode::Char('s') | KeyCode::Char('q') => stop::request_by_key(),
                    _ if ctrl_c => stop::request_by_key(),
                    KeyCode::Char('e') | KeyCode::Char('E') | KeyCode::Char('!') => stop::emergency_by_key(),
                    _ => {}
                }
            }
        }
    }
}

/// The smallest terminal the full view fits: the header's line whole (a landing's "remaining
/// at most" included), u's and eps's charts 3 rows of plot each and theta's 6 with its legend,
/// the link and messages panels and the key line (tested: `a_full_view_has_rows_to_plot`).
pub const MIN_SIZE: (u16, u16) = (100, 36);

fn draw(f: &mut Frame, s: &Shared, rig: bool) {
    let area = f.area();
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        draw_compact(f, s, rig);
        return;
    }
    let rows = Layout::default()
        .direction(Direction::Vertical)
        .constraints([Constraint::Length(3), Constraint::Min(12), Constraint::Length(8), Constraint::Length(1)])
        .split(f.area());
    draw_status(f, rows[0], s, rig);
    let charts = Layout::default()
        .direction(Direction::Vertical)
        .constraints([Constraint::Percentage(40), Constraint::Percentage(30), Constraint::Percentage(30)])
        .split(rows[1]);
    chart(
        f,
        charts[0],
        "theta [deg]",
        &[("theta_ref", &s.series[0], Color::White), ("theta", &s.series[1], Color::Cyan)],
        s.t,
    );
    chart(f, charts[1], "u [V]", &[("u", &s.series[2], Color::Yellow)], s.t);
    chart(f, charts[2], "eps [deg s]", &[("eps", &s.series[3], Color::Magenta)], s.t);
    let bottom = Layout::default()
        .direction(Direction::Horizontal)
        .constraints([Constraint::Length(44), Constraint::Min(20)])
        .split(rows[2]);
    let v = &s.latest;
    let health: Vec<Line> = if rig {
        [
            ("lateness", format!("{:.2} ms ({} late steps)", v[5] * 1e3, v[6])),
            ("sample age", format!("{:.1} ms", v[7] * 1e3)),
            ("round trip", format!("{:.2} ms", v[8] * 1e3)),
            ("stale steps", format!("{}", v[9])),
            ("lost telemetry", format!("{}", v[10])),
            ("rx errors", format!("{} (rig) {} (host)", v[11], v[12])),
        ]
        .iter()
        .map(|(k, v)| Line::from(format!("{k:<15} {v}")))
        .collect()
    } else {
        vec![Line::from("the model (no link)")]
    };
    f.render_widget(Paragraph::new(health).block(Block::default().borders(Borders::ALL).title(" link ")), bottom[0]);
    let height = usize::from(bottom[1].height.saturating_sub(2));
    let log: Vec<Line> =
        s.log.iter().skip(s.log.len().saturating_sub(height)).map(|l| Line::from(l.as_str())).collect();
    f.render_widget(Paragraph::new(log).block(Block::default().borders(Borders::ALL).title(" messages ")), bottom[1]);
    let keys = Line::from(vec![
        Span::styled(" s ", Style::default().add_modifier(Modifier::REVERSED)),
        Span::raw(" stop (motors off, everything kept)   "),
        Span::styled(" e ", Style::default().add_modifier(Modifier::REVERSED).fg(Color::Red)),
        Span::raw(" emergency stop (ESTOP, exit now)"),
    ]);
    f.render_widget(Paragraph::new(keys), rows[3]);
}

/// A terminal too small for the charts: the state, the latest values and the keys, and what
/// size the full view needs (the run goes on either way).
fn draw_compact(f: &mut Frame, s: &Shared, rig: bool) {
    let area = f.area();
    let phase = s.phase.map_or("starting", |p| p.word(rig));
    let v = &s.latest;
    let mut lines = vec![
        Line::from(format!("run {} of {}: {} [{phase}] t = {:.2} s", s.run.0, s.run.1, s.label, s.t)),
        Line::from(format!(
            "theta_ref {:.1} deg  theta {:.1} deg  u {:.2} V",
            v[1].to_degrees(),
            v[2].to_degrees(),
            v[3]
        )),
        Line::from(vec![
            Span::styled(" s ", Style::default().add_modifier(Modifier::REVERSED)),
            Span::raw(" stop  "),
            Span::styled(" e ", Style::default().add_modifier(Modifier::REVERSED).fg(Color::Red)),
            Span::raw(" emergency stop"),
        ]),
        Line::from(format!(
            "This terminal is {} x {}: the charts need {} x {} or more (enlarge it; the run goes on).",
            area.width, area.height, MIN_SIZE.0, MIN_SIZE.1
        )),
    ];
    if let Some(e) = &s.ended {
        lines.insert(1, Line::from(e.as_str()));
    }
    f.render_widget(Paragraph::new(lines).wrap(ratatui::widgets::Wrap { trim: true }), area);
}

fn draw_status(f: &mut Frame, area: Rect, s: &Shared, rig: bool) {
    let phase = s.phase.map_or("starting", |p| p.word(rig));
    let colour = match s.phase {
        Some(Phase::Running | Phase::Landing) if rig => Color::Red,
        Some(Phase::Running) => Color::Green,
        Some(Phase::Stopped) => Color::Gray,
        Some(Phase::Fault) => Color::LightRed,
        _ => Color::Yellow,
    };
    let elapsed = s.started.map_or(0.0, |t| t.elapsed().as_secs_f64());
    let remaining = (s.landing_until.unwrap_or(s.n as f64 * STEP) - s.t).max(0.0);
    let mut spans = vec![
        Span::raw(format!(" run {} of {}: {}  ", s.run.0, s.run.1, s.label)),
        Span::styled(format!(" {phase} "), Style::default().bg(colour).fg(Color::Black)),
        Span::raw(format!(
            "  t = {:.2} s   elapsed {elapsed:.1} s   remaining {}{remaining:.1} s",
            s.t,
            if s.landing_until.is_some() { "at most " } else { "" }
        )),
    ];
    if let (Some(Phase::Resting), Some((w, th, rate))) = (s.phase, s.resting) {
        spans.push(Span::raw(format!(
            "   waited {w:.0} s: theta {:.2} deg, rate {:.2} deg/s",
            th.to_degrees(),
            rate.to_degrees()
        )));
    }
    if let Some(e) = &s.ended {
        spans.push(Span::raw(format!("   {e}")));
    }
    let title = if rig { " fmu-build run: the rig " } else { " fmu-build run: the model, paced in real time " };
    f.render_widget(Paragraph::new(Line::from(spans)).block(Block::default().borders(Borders::ALL).title(title)), area);
}

/// A named series of (t, value) points and its colour.
type Series<'a> = (&'a str, &'a VecDeque<(f64, f64)>, Color);

fn chart(f: &mut Frame, area: Rect, title: &str, series: &[Series], t: f64) {
    // No more points than the chart has braille columns (two per cell): the drawing thread's
    // work, on a 2-core machine shared with the rig loop, stays small.
    let columns = usize::from(area.width.max(1)) * 2;
    let data: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|(_, s, _)| {
            let every = s.len().div_ceil(columns).max(1);
            s.iter().step_by(every).copied().collect()
        })
        .collect();
    let (lo, hi) = data.iter().flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (lo, hi) = if lo.is_finite() && hi.is_finite() { (lo, hi) } else { (-1.0, 1.0) };
    let pad = ((hi - lo) * 0.1).max(0.01);
    let x0 = (t - WINDOW).max(0.0);
    let datasets: Vec<Dataset> = series
        .iter()
        .zip(&data)
        .map(|((name, _, c), d)| {
            Dataset::default()
                .name(*name)
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::default().fg(*c))
                .data(d)
        })
        .collect();
    let c = Chart::new(datasets)
        // The legend only where two series share a chart (theta_ref and theta).
        .hidden_legend_constraints((Constraint::Ratio(1, 3), Constraint::Ratio(2, 3)))
        .legend_position((series.len() > 1).then_some(ratatui::widgets::LegendPosition::TopRight))
        .block(Block::default().borders(Borders::ALL).title(format!(" {title} ")))
        .x_axis(
            Axis::default().bounds([x0, x0 + WINDOW]).labels([format!("{x0:.0} s"), format!("{:.0} s", x0 + WINDOW)]),
        )
        .y_axis(
            Axis::default()
                .bounds([lo - pad, hi + pad])
                .labels([format!("{:.1}", lo - pad), format!("{:.1}", hi + pad)]),
        );
    f.render_widget(c, area);
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::backend::TestBackend;

    /// The screen's text at `width` x `height`, drawing a run 12 s in, landing after it.
    fn screen(width: u16, height: u16, phase: Phase) -> String {
        let mut s =
            Shared { label: "A lqi".into(), run: (1, 2), phase: Some(phase), n: 30_000, t: 12.0, ..Default::default() };
        for k in 0..600 {
            let t = k as f64 * 0.02;
            s.series[0].push_back((t, 60.0));
            s.series[1].push_back((t, 60.0 * (1.0 - (-t).exp())));
            s.series[2].push_back((t, 5.0));
            s.series[3].push_back((t, 0.1));
        }
        s.latest = [12.0, 1.0, 0.9, 5.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        if phase == Phase::Landing {
            s.landing_until = Some(20.0);
        }
        let mut terminal = Terminal::new(TestBackend::new(width, height)).expect("a test terminal");
        terminal.draw(|f| draw(f, &s, true)).expect("draws");
        let buffer = terminal.backend().buffer().clone();
        let mut text = String::new();
        for y in 0..height {
            for x in 0..width {
                text.push_str(buffer[(x, y)].symbol());
            }
            text.push('\n');
        }
        text
    }

    #[test]
    fn the_smallest_full_view_shows_every_part() {
        let (w, h) = MIN_SIZE;
        let text = screen(w, h, Phase::Running);
        for part in [
            "run 1 of 2: A lqi",
            "armed",
            "theta [deg]",
            "theta_ref",
            "u [V]",
            "eps [deg s]",
            " link ",
            " messages ",
            "emergency stop",
        ] {
            assert!(text.contains(part), "{part} missing at {w}x{h}:\n{text}");
        }
        assert!(!text.contains("This terminal is"), "{text}");
    }

    #[test]
    fn a_full_view_has_rows_to_plot() {
        let (w, h) = MIN_SIZE;
        let text = screen(w, h, Phase::Landing);
        let lines: Vec<&str> = text.lines().collect();
        // Rows of a chart's plot: from its title line to its x axis (the line whose first
        // mark after the border is the axis's corner; the legend's box has one further right).
        let axis = |l: &str| l.trim_start_matches('│').trim_start().starts_with('└');
        let plot_rows = |title: &str| {
            let top = lines.iter().position(|l| l.contains(title)).expect(title);
            lines[top + 1..].iter().take_while(|l| !axis(l)).count()
        };
        assert!(plot_rows("theta [deg]") >= 6, "{text}");
        assert!(plot_rows("u [V]") >= 3 && plot_rows("eps [deg s]") >= 3, "{text}");
        assert!(text.contains("remaining at most 8.0 s"), "the header's line whole:\n{text}");
    }

    #[test]
    fn a_smaller_terminal_says_so_and_keeps_the_state_and_keys() {
        for (w, h) in [(MIN_SIZE.0 - 1, MIN_SIZE.1), (MIN_SIZE.0, MIN_SIZE.1 - 1), (80, 24), (80, 32), (40, 10)] {
            let text = screen(w, h, Phase::Running);
            let flat: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
            let size = format!("This terminal is {w} x {h}: the charts need {} x {} or more", MIN_SIZE.0, MIN_SIZE.1);
            assert!(flat.contains(&size), "{w}x{h}:\n{text}");
            assert!(flat.contains("[armed]") && flat.contains("emergency stop"), "{w}x{h}:\n{text}");
        }
    }

    #[test]
    fn the_landing_is_shown_with_its_own_time_left() {
        let text = screen(MIN_SIZE.0 + 20, MIN_SIZE.1, Phase::Landing);
        assert!(text.contains(" landing ") && text.contains("remaining at most 8.0 s"), "{text}");
    }
}
