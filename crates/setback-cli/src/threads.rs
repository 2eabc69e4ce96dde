//! The command's thread pool: rayon's global one, with the main thread as
//! one of its threads and the others polling for work while the command
//! runs.

use std::time::{Duration, Instant};

/// How long a pool thread keeps polling for work after its last job
/// before it sleeps as rayon's threads do: longer than any pause between
/// a small solid's parallel stages, short against a large solid's run.
pub const KEEP_AWAKE: Duration = Duration::from_millis(20);

/// Starts the pool, before the arguments are parsed and the input read.
/// Does nothing if a pool exists (it is then used as it is).
///
/// The main thread is one of its threads, so a parallel stage it starts
/// runs on it and one more thread (on two cores), not on two others while
/// it waits. The other threads poll for work ([`KEEP_AWAKE`]): a sleeping
/// thread takes tens of microseconds to milliseconds to wake on a virtual
/// machine, as long as a small solid's stages, and was seen to miss them
/// whole (docs/performance.md, "Threads and files").
pub fn start() {
    let _ = rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .start_handler(|_| stay_awake(KEEP_AWAKE))
        .build_global();
}

/// Runs the pool's jobs as they come, yielding the core between polls,
/// until none has come for `idle`; then the thread goes on as rayon's do.
fn stay_awake(idle: Duration) {
    let mut last = Instant::now();
    loop {
        match rayon::yield_now() {
            Some(rayon::Yield::Executed) => last = Instant::now(),
            Some(rayon::Yield::Idle) if last.elapsed() < idle => std::thread::yield_now(),
            _ => return,
        }
    }
}
