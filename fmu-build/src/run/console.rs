//! Printing that never fails a run: once the terminal is gone (its window closed, an SSH
//! session dropped: SIGHUP) println! would panic on EIO, and the outputs not yet written
//! would be lost. A line that cannot be printed is dropped; the files are what count.

use std::io::Write;

/// A line on stdout.
pub fn out(line: &str) {
    let _ = writeln!(std::io::stdout(), "{line}");
}

/// A line on stderr.
pub fn err(line: &str) {
    let _ = writeln!(std::io::stderr(), "{line}");
}
