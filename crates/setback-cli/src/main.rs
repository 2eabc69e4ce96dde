//! `setback`: round polyhedral vertices and whole solids with exact G1 blends.
//!
//! Subcommands: `demo` (the gallery), `examples` (the built-in vertices),
//! `vertex` (blend one vertex), `sheet` (pictures side by side), `check`
//! (the seams of an exact-geometry file), `render` (a picture of a file) and
//! `round` (round every edge and vertex of a solid: a mesh file or a
//! built-in shape like `menger:2`).
//!
//! The command holds no geometry: it parses the command line, calls the
//! libraries (`setback-blend` to blend, `setback-solid` to read mesh files
//! and round solids, `setback-output` to mesh, write and draw), writes files
//! and prints.
//!
//! Output: results (what was written, continuity summaries, check tables)
//! go to stdout; errors go to stderr as one line, `setback: error: ...`,
//! with these exit statuses:
//!
//! | status | meaning |
//! | --- | --- |
//! | 0 | success |
//! | 1 | `setback check`: some seam does not meet its claim |
//! | 2 | bad usage or unreadable input (flag, missing or malformed file, unknown example) |
//! | 3 | infeasible geometry (a setback too small, parallel edges, faces too sharp, ...) |
//! | 4 | an output file could not be written |
//! | 5 | internal error (a bug) |

/// `println!` that ignores a closed stdout (`setback examples | head -1`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

mod cli; // every subcommand, flag and help text (clap)
mod cmd; // one module per subcommand
mod failure; // why a command failed, and its exit status
mod picture; // camera, render options, captions and sheets
mod report; // a vertex blend's continuity report as text
mod source; // a vertex from the catalog or a spec file
mod step; // STEP output of solids and vertex blends
mod stopwatch; // wall-clock laps of a command's stages (--timings)
mod threads; // the thread pool: the main thread in it, the others kept awake
mod write; // output files: formats by extension, meshes, pictures

use clap::{CommandFactory, Parser};
use cli::{Cli, Command, DemoArgs};
use failure::{Exit, Failure, Outcome};
use std::process::ExitCode;

fn main() -> ExitCode {
    tune_allocator();
    threads::start();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(e),
    };
    // A panic is a bug: one line, exit 5, no backtrace.
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic".into());
        let place = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!("setback: internal error: {what}{place} (please report this)");
    }));
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(failure)) => {
            eprintln!("setback: error: {}", failure.message);
            ExitCode::from(failure.exit as u8)
        }
        Err(_) => ExitCode::from(Exit::Internal as u8),
    }
}

/// glibc's allocator set for a process that allocates and frees much for
/// a few seconds and exits: freed memory is kept for reuse rather than
/// handed back and faulted in again, blocks up to 32 MiB come from the
/// heap, which grows 4 MiB at a time: fewer page faults and system calls
/// (measured in docs/performance.md).
fn tune_allocator() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `mallopt` sets allocator parameters, before any thread starts.
    unsafe {
        libc::mallopt(libc::M_TRIM_THRESHOLD, 64 << 20);
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TOP_PAD, 4 << 20);
    }
}

fn run(cli: Cli) -> Outcome {
    match cli.command {
        None => cmd::demo::run(&DemoArgs::default()),
        Some(Command::Demo(args)) => cmd::demo::run(&args),
        Some(Command::Examples(args)) => cmd::examples::run(&args),
        Some(Command::Vertex(args)) => cmd::vertex::run(&args),
        Some(Command::Sheet(args)) => cmd::sheet::run(&args),
        Some(Command::Check(args)) => cmd::check::run(&args),
        Some(Command::Render(args)) => cmd::render::run(&args),
        Some(Command::Round(args)) => cmd::round::run(&args),
    }
}

/// Help and version go to stdout (exit 0); a usage error becomes one line
/// naming the flag and the help to read (exit 2).
fn usage_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = e.print();
        return ExitCode::SUCCESS;
    }
    let text = e.render().to_string();
    // The first line, with any indented lines below it that it introduces
    // ("the following required arguments were not provided:").
    let mut lines = text.lines();
    let mut message = lines
        .next()
        .unwrap_or("invalid command line")
        .trim_start_matches("error: ")
        .to_string();
    if message.ends_with(':') {
        let items: Vec<&str> = lines
            .take_while(|l| l.starts_with("  "))
            .map(str::trim)
            .collect();
        message = format!("{} {}", message, items.join(", "));
    }
    // The subcommand whose help to read: the first argument naming one.
    let command = Cli::command();
    let sub = std::env::args().skip(1).find(|a| {
        command
            .get_subcommands()
            .any(|s| s.get_name() == a.as_str())
    });
    let help = match sub {
        Some(sub) => format!("setback {sub} --help"),
        None => "setback --help".into(),
    };
    let failure = Failure::input(format!("{message} (see `{help}`)"));
    eprintln!("setback: error: {}", failure.message);
    ExitCode::from(failure.exit as u8)
}
