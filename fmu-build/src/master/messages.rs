//! Where the FMUs' log messages go. By default each is printed on stderr as it comes; while
//! a live view owns the terminal it takes them instead (printing would tear its screen), and
//! hands them back when it closes. The latest problem message is kept too, so that a failed
//! call's error can say why instead of pointing at the log.

use std::sync::mpsc::Sender;
use std::sync::Mutex;

/// The live view's channel while it runs; None: stderr.
static CAPTURE: Mutex<Option<Sender<String>>> = Mutex::new(None);
/// The newest message with a non-OK status, taken by the error of the call that failed.
static LAST_PROBLEM: Mutex<Option<String>> = Mutex::new(None);

/// One message of an FMU: `problem` is a non-OK status (Warning and worse); events (OK)
/// reach here only from the FMUs whose events the user should see (the rig adapter's).
pub fn emit(line: String, problem: bool) {
    if problem {
        if let Ok(mut last) = LAST_PROBLEM.lock() {
            *last = Some(line.clone());
        }
    }
    let sent = CAPTURE.lock().ok().and_then(|c| c.as_ref().map(|tx| tx.send(line.clone()).is_ok()));
    if sent != Some(true) {
        crate::run::console::err(&line);
    }
}

/// The newest problem message since the last call (the reason of a call that just failed).
pub fn take_last_problem() -> Option<String> {
    LAST_PROBLEM.lock().ok().and_then(|mut l| l.take())
}

/// Sends the messages to `tx` until `release` (a live view).
pub fn capture(tx: Sender<String>) {
    if let Ok(mut c) = CAPTURE.lock() {
        *c = Some(tx);
    }
}

/// Messages go to stderr again.
pub fn release() {
    if let Ok(mut c) = CAPTURE.lock() {
        *c = None;
    }
}

/// The error of a call that returned `status`: the call, and the FMU's own reason when it
/// logged one.
pub fn call_failed(who: &str, what: &str, status: &str) -> String {
    match take_last_problem() {
        Some(why) => format!("{who}: {what} returned {status}: {}", strip_tags(&why)),
        None => format!("{who}: {what} returned {status}"),
    }
}

/// A message line without its "[status] [category] " prefix.
fn strip_tags(line: &str) -> &str {
    let mut rest = line;
    for _ in 0..2 {
        if let Some(r) = rest.strip_prefix('[').and_then(|r| r.split_once("] ")) {
            rest = r.1;
        }
    }
    rest
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_failed_call_names_the_fmu_reason() {
        super::emit("[Error] [logStatusError] fmi2DoStep: the master is too slow".into(), true);
        let e = super::call_failed("plant_A_lqi", "fmi2DoStep", "Error");
        assert_eq!(e, "plant_A_lqi: fmi2DoStep returned Error: fmi2DoStep: the master is too slow");
        assert_eq!(super::call_failed("x", "f", "Error"), "x: f returned Error");
    }
}
