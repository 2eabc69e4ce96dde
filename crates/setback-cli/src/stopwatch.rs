//! `--timings`: the wall time of each stage of a command, on stderr.

use std::time::Instant;

/// Prints `timing: STAGE MS ms` on stderr as each stage ends, if enabled.
pub struct Stopwatch {
    last: Option<Instant>,
}

impl Stopwatch {
    /// A stopwatch started now, or one that prints nothing.
    pub fn new(enabled: bool) -> Self {
        Stopwatch {
            last: enabled.then(Instant::now),
        }
    }

    /// Ends `stage`: prints the time since the last stage ended (or the
    /// stopwatch started) and starts the next.
    pub fn lap(&mut self, stage: &str) {
        if let Some(last) = &mut self.last {
            let now = Instant::now();
            eprintln!(
                "timing: {stage} {:.1} ms",
                (now - *last).as_secs_f64() * 1e3
            );
            *last = now;
        }
    }
}
